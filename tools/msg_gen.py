#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""apflight message generator.

Reads PX4-style .msg files and writes, into --out:
  apflight/msg/<name>.hpp   plain struct per message (fixed-size arrays, no heap) + topic traits
  apflight/msg/topics.hpp   topic ids, the topic table (name, sizes, queue length, ULog format)
  apflight/msg/all_finite.hpp  per message: the first non-finite floating-point field, if any
  apflight/msg/topics.cpp   the table and the registry of bus storage
  idl/<name>.idl            OMG IDL for the DDS bridge (ROS 2 naming: apflight_msgs::msg::dds_::Name_)

.msg syntax (one declaration a line, '#' starts a comment that documents the field):
  uint64 timestamp          # mandatory first field, microseconds
  float32[3] position_m     # fixed-size arrays only
  uint8 MODE_HOLD = 3       # constants: UPPER_CASE name = value
  # QUEUE_LENGTH 4          # optional: bus queue length (power of two, default 1)
  # MAX_INSTANCES 4         # optional: multi-instance topics (default 1)
  # SHARED_WRITERS          # optional: several publishers write one instance (their writes
                            # serialise on the instance's lock; default: one writer each)
Fields are laid out in order of decreasing alignment (stable), so structs have no interior
padding and the ULog data format is the struct's bytes without trailing padding.
"""
import argparse
import os
import re
import sys

TYPES = {
    # msg type: (c++ type, size, ulog type, idl type)
    "bool": ("bool", 1, "bool", "boolean"),
    "int8": ("int8_t", 1, "int8_t", "int8"),
    "uint8": ("uint8_t", 1, "uint8_t", "octet"),
    "int16": ("int16_t", 2, "int16_t", "short"),
    "uint16": ("uint16_t", 2, "uint16_t", "unsigned short"),
    "int32": ("int32_t", 4, "int32_t", "long"),
    "uint32": ("uint32_t", 4, "uint32_t", "unsigned long"),
    "int64": ("int64_t", 8, "int64_t", "long long"),
    "uint64": ("uint64_t", 8, "uint64_t", "unsigned long long"),
    "float32": ("float", 4, "float", "float"),
    "float64": ("double", 8, "double", "double"),
    "char": ("char", 1, "char", "char"),
}
NAME_RE = re.compile(r"^[a-z][a-z0-9_]*$")
# OMG IDL 4 keywords a field name may collide with (case-insensitively); such names are written
# with IDL's escape prefix '_', which leaves the member name (and the C/C++ field) unchanged.
IDL_KEYWORDS = {
    "abstract", "any", "alias", "attribute", "bitfield", "bitmask", "bitset", "boolean", "case",
    "char", "component", "connector", "const", "consumes", "context", "custom", "default",
    "double", "emits", "enum", "eventtype", "exception", "factory", "false", "finder", "fixed",
    "float", "getraises", "getter", "home", "import", "in", "inout", "interface", "local", "long",
    "manages", "map", "mirrorport", "module", "multiple", "native", "object", "octet", "oneway",
    "out", "primarykey", "private", "port", "porttype", "provides", "public", "publishes",
    "raises", "readonly", "setraises", "setter", "sequence", "short", "string", "struct",
    "supports", "switch", "true", "truncatable", "typedef", "typeid", "typename", "typeprefix",
    "unsigned", "union", "uses", "valuebase", "valuetype", "void", "wchar", "wstring", "int8",
    "uint8", "int16", "int32", "int64", "uint16", "uint32", "uint64",
}
CONST_RE = re.compile(r"^[A-Z][A-Z0-9_]*$")


class MsgError(Exception):
    pass


def camel(name: str) -> str:
    return "".join(p.capitalize() for p in name.split("_"))


def parse(path: str) -> dict:
    name = os.path.splitext(os.path.basename(path))[0]
    if not NAME_RE.match(name):
        raise MsgError(f"{path}: message name '{name}' must be lower_snake_case")
    msg = {"name": name, "type": camel(name), "fields": [], "constants": [], "doc": [],
           "queue_length": 1, "max_instances": 1, "shared_writers": False, "path": path}
    seen = set()
    with open(path, encoding="utf-8") as f:
        for lineno, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            code, _, comment = line.partition("#")
            code = code.strip()
            comment = comment.strip()
            where = f"{path}:{lineno}"
            if not code:
                m = re.match(r"^(QUEUE_LENGTH|MAX_INSTANCES)\s+(\d+)$", comment)
                if m:
                    key = m.group(1).lower()
                    msg[key] = int(m.group(2))
                elif comment == "SHARED_WRITERS":
                    msg["shared_writers"] = True
                elif comment.startswith("SPDX-License-Identifier:"):
                    pass  # the licence line, not documentation of the message
                elif comment and not msg["fields"]:
                    msg["doc"].append(comment)
                continue
            m = re.match(r"^(\w+)(?:\[(\d+)\])?\s+(\w+)\s*(?:=\s*(\S+))?$", code)
            if not m:
                raise MsgError(f"{where}: cannot parse '{code}'")
            typ, count, fname, value = m.group(1), m.group(2), m.group(3), m.group(4)
            if typ not in TYPES:
                raise MsgError(f"{where}: unknown type '{typ}'")
            if value is not None:
                if count is not None or not CONST_RE.match(fname):
                    raise MsgError(f"{where}: constants are scalar and UPPER_CASE")
                msg["constants"].append({"type": typ, "name": fname, "value": value, "doc": comment})
                continue
            if not NAME_RE.match(fname):
                raise MsgError(f"{where}: field '{fname}' must be lower_snake_case")
            if fname in seen:
                raise MsgError(f"{where}: duplicate field '{fname}'")
            seen.add(fname)
            n = int(count) if count is not None else 0
            if count is not None and n < 1:
                raise MsgError(f"{where}: array size must be >= 1")
            msg["fields"].append({"type": typ, "name": fname, "count": n, "doc": comment, "order": len(msg["fields"])})
    fields = msg["fields"]
    if not fields or fields[0]["name"] != "timestamp" or fields[0]["type"] != "uint64" or fields[0]["count"]:
        raise MsgError(f"{path}: the first field must be 'uint64 timestamp'")
    q = msg["queue_length"]
    if q < 1 or q > 64 or (q & (q - 1)):
        raise MsgError(f"{path}: QUEUE_LENGTH must be a power of two in 1..64")
    if not 1 <= msg["max_instances"] <= 8:
        raise MsgError(f"{path}: MAX_INSTANCES must be in 1..8")
    # decreasing alignment, stable: no interior padding
    msg["fields"] = sorted(fields, key=lambda fl: (-TYPES[fl["type"]][1], fl["order"]))
    offset = 0
    for fl in msg["fields"]:
        size = TYPES[fl["type"]][1]
        fl["offset"] = offset
        offset += size * max(fl["count"], 1)
    msg["size_no_padding"] = offset
    return msg


def cxx_decl(fl) -> str:
    ctype = TYPES[fl["type"]][0]
    arr = f"[{fl['count']}]" if fl["count"] else ""
    return f"{ctype} {fl['name']}{arr}{{}};"


def gen_header(msg) -> str:
    out = ["// generated by tools/msg_gen.py from msg/%s.msg, do not edit" % msg["name"],
           "#pragma once", "", "#include <cstddef>", "#include <cstdint>", "",
           '#include "apflight/msg/topic_id.hpp"', "", "namespace apflight::msg {", ""]
    for d in msg["doc"]:
        out.append(f"// {d}")
    out.append(f"struct {msg['type']} {{")
    for c in msg["constants"]:
        ctype = TYPES[c["type"]][0]
        doc = f"  // {c['doc']}" if c["doc"] else ""
        out.append(f"  static constexpr {ctype} {c['name']} = {c['value']};{doc}")
    if msg["constants"]:
        out.append("")
    for fl in msg["fields"]:
        doc = f"  // {fl['doc']}" if fl["doc"] else ""
        out.append(f"  {cxx_decl(fl)}{doc}")
    out.append("};")
    out.append("")
    t = msg["type"]
    out.append(f"template <>")
    out.append(f"struct TopicTraits<{t}> {{")
    out.append(f"  static constexpr TopicId kId = TopicId::{msg['name']};")
    out.append(f'  static constexpr const char* kName = "{msg["name"]}";')
    out.append(f"  static constexpr int kQueueLength = {msg['queue_length']};")
    out.append(f"  static constexpr int kMaxInstances = {msg['max_instances']};")
    out.append(f"  static constexpr bool kSharedWriters = {'true' if msg['shared_writers'] else 'false'};")
    out.append(f"  static constexpr std::size_t kSizeNoPadding = {msg['size_no_padding']};")
    out.append("};")
    out.append("")
    for fl in msg["fields"]:
        out.append(f"static_assert(offsetof({t}, {fl['name']}) == {fl['offset']}, \"layout of {t}::{fl['name']}\");")
    out.append(f"static_assert(sizeof({t}) >= {msg['size_no_padding']});")
    out.append("")
    out.append("}  // namespace apflight::msg")
    out.append("")
    return "\n".join(out)


def ulog_format(msg) -> str:
    parts = []
    for fl in msg["fields"]:
        ut = TYPES[fl["type"]][2]
        arr = f"[{fl['count']}]" if fl["count"] else ""
        parts.append(f"{ut}{arr} {fl['name']};")
    return "".join(parts)


def gen_topic_id(msgs) -> str:
    out = ["// generated by tools/msg_gen.py, do not edit", "#pragma once", "", "#include <cstdint>", "",
           "namespace apflight::msg {", "", "enum class TopicId : uint16_t {"]
    for m in msgs:
        out.append(f"  {m['name']},")
    out.append("};")
    out.append(f"inline constexpr int kTopicCount = {len(msgs)};")
    out.append("")
    out.append("// Compile-time facts of each message type (specialised in the message headers).")
    out.append("template <class T>")
    out.append("struct TopicTraits;")
    out.append("")
    out.append("}  // namespace apflight::msg")
    out.append("")
    return "\n".join(out)


def gen_topics_hpp(msgs) -> str:
    out = ["// generated by tools/msg_gen.py, do not edit", "#pragma once", "", "#include <cstddef>",
           "#include <cstdint>", "", '#include "apflight/msg/topic_id.hpp"', ""]
    for m in msgs:
        out.append(f'#include "apflight/msg/{m["name"]}.hpp"')
    out += ["", "namespace apflight::bus {", "class TopicBufferBase;", "}", "", "namespace apflight::msg {", "",
            "struct TopicMeta {",
            "  const char* name;",
            "  const char* type_name;         // CamelCase message type",
            "  std::size_t size_bytes;        // sizeof the struct",
            "  std::size_t size_no_padding;   // bytes written to a ULog data message",
            "  int queue_length;",
            "  int max_instances;",
            "  const char* ulog_format;       // ULog 'F' message body: type name;...",
            "};", "",
            "extern const TopicMeta kTopicMeta[kTopicCount];",
            "// The bus storage of each topic, by id (for generic users: logger, DDS bridge).",
            "bus::TopicBufferBase& topic_buffer(TopicId id);",
            "// Looks a topic up by name; returns false if there is none.",
            "bool find_topic(const char* name, TopicId* id);", "",
            "}  // namespace apflight::msg", ""]
    return "\n".join(out)


def gen_topics_cpp(msgs) -> str:
    out = ["// generated by tools/msg_gen.py, do not edit", '#include "apflight/msg/topics.hpp"', "",
           "#include <cstring>", "", '#include "bus/topic.hpp"', "", "namespace apflight::msg {", "",
           "const TopicMeta kTopicMeta[kTopicCount] = {"]
    for m in msgs:
        out.append(f'    {{"{m["name"]}", "{m["type"]}", sizeof({m["type"]}), {m["size_no_padding"]}, '
                   f'{m["queue_length"]}, {m["max_instances"]}, "{ulog_format(m)}"}},')
    out.append("};")
    out.append("")
    out.append("bus::TopicBufferBase& topic_buffer(TopicId id) {")
    out.append("  switch (id) {")
    for m in msgs:
        out.append(f"    case TopicId::{m['name']}: return bus::topic_storage<{m['type']}>();")
    out.append("  }")
    out.append(f"  return bus::topic_storage<{msgs[0]['type']}>();")
    out.append("}")
    out.append("")
    out.append("bool find_topic(const char* name, TopicId* id) {")
    out.append("  for (int i = 0; i < kTopicCount; ++i) {")
    out.append("    if (std::strcmp(kTopicMeta[i].name, name) == 0) {")
    out.append("      *id = static_cast<TopicId>(i);")
    out.append("      return true;")
    out.append("    }")
    out.append("  }")
    out.append("  return false;")
    out.append("}")
    out.append("")
    out.append("}  // namespace apflight::msg")
    out.append("")
    return "\n".join(out)


def gen_all_finite(msgs) -> str:
    out = ["// generated by tools/msg_gen.py, do not edit", "#pragma once", "",
           "// first_non_finite(m): name of the first float32/float64 field (or array element's field)",
           "// of m that is NaN or infinite, nullptr if all are finite. The SITL checks every published",
           "// message with it (metrics.json -> invariants).",
           "#include <cmath>", "#include <cstring>", "", '#include "apflight/msg/topics.hpp"', "",
           "namespace apflight::msg {", ""]
    for m in msgs:
        # A field documented with [@nan] uses NaN as a value (PX4's actuator_motors: motor stopped).
        floats = [fl for fl in m["fields"]
                  if fl["type"] in ("float32", "float64") and "[@nan]" not in fl["doc"]]
        arg = " m" if floats else ""
        out.append(f"inline const char* first_non_finite(const {m['type']}&{arg}) {{")
        for fl in floats:
            if fl["count"]:
                out.append(f"  for (const auto v : m.{fl['name']})")
                out.append(f'    if (!std::isfinite(v)) return "{fl["name"]}";')
            else:
                out.append(f'  if (!std::isfinite(m.{fl["name"]})) return "{fl["name"]}";')
        out.append("  return nullptr;")
        out.append("}")
        out.append("")
    out.append("// The same by topic id, for a message held as bytes (topic_buffer(id).size_bytes()).")
    out.append("inline const char* first_non_finite(TopicId id, const void* bytes) {")
    out.append("  switch (id) {")
    for m in msgs:
        out.append(f"    case TopicId::{m['name']}: {{")
        out.append(f"      {m['type']} m;")
        out.append("      std::memcpy(static_cast<void*>(&m), bytes, sizeof m);")
        out.append("      return first_non_finite(m);")
        out.append("    }")
    out.append("  }")
    out.append("  return nullptr;")
    out.append("}")
    out.append("")
    out.append("}  // namespace apflight::msg")
    out.append("")
    return "\n".join(out)


def gen_idl(msg) -> str:
    out = [f"// generated by tools/msg_gen.py from msg/{msg['name']}.msg, do not edit",
           "module apflight_msgs {", "  module msg {", "    module dds_ {"]
    for c in msg["constants"]:
        it = TYPES[c["type"]][3]
        out.append(f"      const {it} {msg['type']}__{c['name']} = {c['value']};")
    out.append(f"      struct {msg['type']}_ {{")
    for fl in msg["fields"]:
        it = TYPES[fl["type"]][3]
        arr = f"[{fl['count']}]" if fl["count"] else ""
        name = "_" + fl["name"] if fl["name"].lower() in IDL_KEYWORDS else fl["name"]
        out.append(f"        {it} {name}{arr};")
    out.append("      };")
    out += ["    };", "  };", "};", ""]
    return "\n".join(out)


def write_if_changed(path: str, text: str) -> None:
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            if f.read() == text:
                return
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("msgs", nargs="+")
    args = ap.parse_args()
    try:
        msgs = sorted((parse(p) for p in args.msgs), key=lambda m: m["name"])
    except MsgError as e:
        print(f"msg_gen: error: {e}", file=sys.stderr)
        return 1
    mdir = os.path.join(args.out, "apflight", "msg")
    for m in msgs:
        write_if_changed(os.path.join(mdir, f"{m['name']}.hpp"), gen_header(m))
        write_if_changed(os.path.join(args.out, "idl", f"{m['name']}.idl"), gen_idl(m))
    write_if_changed(os.path.join(mdir, "topic_id.hpp"), gen_topic_id(msgs))
    write_if_changed(os.path.join(mdir, "topics.hpp"), gen_topics_hpp(msgs))
    write_if_changed(os.path.join(mdir, "topics.cpp"), gen_topics_cpp(msgs))
    write_if_changed(os.path.join(mdir, "all_finite.hpp"), gen_all_finite(msgs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
