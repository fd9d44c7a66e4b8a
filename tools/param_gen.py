#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""apflight parameter generator.

Reads the module.yaml files declaring parameters (next to their module, like PX4) and writes
apflight/param/param_table.{hpp,cpp} (--out: the parameter ids and their definitions) and the
parameter reference in Markdown (--markdown FILE: docs/parameters.md; --check FILE: fail with a
diff if FILE is not what --markdown would write).

module.yaml:
  module_name: mpc
  parameters:
    MPC_HORIZON_S:
      type: float            # float | int32 | bool
      default: 1.0
      min: 0.2               # optional for bool
      max: 3.0
      unit: s
      description:
        short: Prediction horizon of the MPC.   # one line: what it is
        long: Longer horizons ...               # optional: range, effect, when to change it
      in_flight: true        # optional: may be changed while airborne (default false)

Names are at most 16 characters: MAVLink's PARAM protocol carries them in a 16-byte field.
"""
import argparse
import difflib
import math
import os
import re
import sys

import yaml

NAME_RE = re.compile(r"^[A-Z][A-Z0-9_]{1,15}$")
TYPES = {"float": "kFloat", "int32": "kInt32", "bool": "kBool"}
KEYS = {"type", "default", "min", "max", "unit", "description", "in_flight"}
DESCRIPTION_KEYS = {"short", "long"}


class ParamError(Exception):
    pass


def one_line(text) -> str:
    return " ".join(str(text).split())


def description(where: str, d) -> tuple:
    """(short, long) of a description: a string (short only) or a mapping {short, long}."""
    if isinstance(d, dict):
        unknown = set(d) - DESCRIPTION_KEYS
        if unknown or "short" not in d:
            raise ParamError(f"{where}: description needs 'short' (and may have 'long'), got {sorted(d)}")
        return one_line(d["short"]), one_line(d.get("long", ""))
    return one_line(d), ""


def load(paths):
    params = []
    seen = {}
    for path in paths:
        with open(path, encoding="utf-8") as f:
            doc = yaml.safe_load(f) or {}
        module = doc.get("module_name")
        if not isinstance(module, str):
            raise ParamError(f"{path}: missing module_name")
        for name, d in (doc.get("parameters") or {}).items():
            where = f"{path}: {name}"
            if not NAME_RE.match(str(name)):
                raise ParamError(f"{where}: names are UPPER_SNAKE_CASE, at most 16 characters (MAVLink param_id)")
            if name in seen:
                raise ParamError(f"{where}: already declared in {seen[name]}")
            seen[name] = path
            if not isinstance(d, dict):
                raise ParamError(f"{where}: expected a mapping")
            unknown = set(d) - KEYS
            if unknown:
                raise ParamError(f"{where}: unknown keys {sorted(unknown)}")
            typ = d.get("type")
            if typ not in TYPES:
                raise ParamError(f"{where}: type must be one of {sorted(TYPES)}")
            if "default" not in d or "description" not in d:
                raise ParamError(f"{where}: default and description are required")
            if typ == "bool":
                lo, hi, default = 0.0, 1.0, 1.0 if d["default"] else 0.0
            else:
                if "min" not in d or "max" not in d:
                    raise ParamError(f"{where}: min and max are required for {typ}")
                lo, hi, default = float(d["min"]), float(d["max"]), float(d["default"])
                if typ == "int32" and any(v != int(v) for v in (lo, hi, default)):
                    raise ParamError(f"{where}: int32 bounds and default must be integers")
            if not all(math.isfinite(v) for v in (lo, hi, default)) or not lo <= default <= hi:
                raise ParamError(f"{where}: need finite min <= default <= max")
            short, long = description(where, d["description"])
            if not short:
                raise ParamError(f"{where}: the description is empty")
            params.append({"name": name, "type": TYPES[typ], "default": default, "min": lo, "max": hi,
                           "unit": str(d.get("unit", "")), "description": short, "long": long,
                           "module": module, "in_flight": bool(d.get("in_flight", False)),
                           "order": len(params)})
    params.sort(key=lambda p: p["name"])
    return params


def number(p, v: float) -> str:
    if p["type"] == "kBool":
        return "true" if v else "false"
    if p["type"] == "kInt32":
        return str(int(v))
    return f"{v:g}"


def cell(text: str) -> str:
    return text.replace("|", "\\|")


def markdown(params) -> str:
    """The parameter reference: one table per module, parameters in declaration order."""
    out = ["# Parameter reference", "",
           "Every parameter of the flight stack and the simulator, generated from the module.yaml files by",
           "`tools/param_gen.py` (build target `apflight_param_gen`; `make param-docs` copies it here). Do",
           "not edit: change the module.yaml and regenerate. Set parameters in a board's params.yaml, with",
           "`--param NAME=VALUE` on the SITL, or over MAVLink / DDS while on the ground (\"in flight\": also",
           "while airborne).", ""]
    modules = sorted({p["module"] for p in params})
    for module in modules:
        out += [f"## {module}", "", "| Name | Description | Default | Range | Unit | In flight |",
                "|---|---|---|---|---|---|"]
        for p in sorted((p for p in params if p["module"] == module), key=lambda p: p["order"]):
            text = cell(p["description"] + (" " + p["long"] if p["long"] else ""))
            rng = "" if p["type"] == "kBool" else f"{number(p, p['min'])} .. {number(p, p['max'])}"
            out.append(f"| `{p['name']}` | {text} | {number(p, p['default'])} | {rng} | {cell(p['unit'])} | "
                       f"{'yes' if p['in_flight'] else 'no'} |")
        out.append("")
    return "\n".join(out)


def write_if_changed(path: str, text: str) -> None:
    if os.path.exists(path) and open(path, encoding="utf-8").read() == text:
        return
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def check(path: str, text: str) -> int:
    try:
        with open(path, encoding="utf-8") as f:
            current = f.read()
    except OSError as e:
        print(f"param_gen: cannot read {path}: {e}", file=sys.stderr)
        return 1
    if current == text:
        return 0
    sys.stdout.writelines(difflib.unified_diff(current.splitlines(True), text.splitlines(True),
                                               path, "generated from module.yaml"))
    print(f"param_gen: {path} is out of date: run `make param-docs`", file=sys.stderr)
    return 1


def cstr(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", help="folder for apflight/param/param_table.{hpp,cpp}")
    ap.add_argument("--markdown", help="write the parameter reference here")
    ap.add_argument("--check", help="compare this parameter reference with the generated one")
    ap.add_argument("files", nargs="*")
    args = ap.parse_args()
    if not (args.out or args.markdown or args.check):
        ap.error("nothing to do: give --out, --markdown or --check")
    try:
        params = load(args.files)
    except (ParamError, yaml.YAMLError, ValueError, TypeError) as e:
        print(f"param_gen: error: {e}", file=sys.stderr)
        return 1
    if args.markdown:
        write_if_changed(args.markdown, markdown(params))
    if args.check:
        return check(args.check, markdown(params))
    if args.out:
        write_tables(args.out, params)
    return 0


def write_tables(out_dir: str, params) -> None:
    d = os.path.join(out_dir, "apflight", "param")
    os.makedirs(d, exist_ok=True)
    hpp = ["// generated by tools/param_gen.py, do not edit", "#pragma once", "", "#include <cstdint>", "",
           "namespace apflight::param {", "", "enum class Type : uint8_t { kFloat, kInt32, kBool };", "",
           "struct Def {", "  const char* name;", "  Type type;", "  double default_value;", "  double min;",
           "  double max;", "  const char* unit;", "  const char* module;", "  const char* description;",
           "  bool in_flight;  // may be changed while airborne", "};", "",
           f"inline constexpr int kParamCount = {len(params)};", "", "enum class Id : uint16_t {"]
    hpp += [f"  {p['name']}," for p in params]
    hpp += ["  kInvalid,", "};", "", "extern const Def kDefs[kParamCount > 0 ? kParamCount : 1];", "",
            "}  // namespace apflight::param", ""]
    cpp = ["// generated by tools/param_gen.py, do not edit", '#include "apflight/param/param_table.hpp"', "",
           "namespace apflight::param {", "", "const Def kDefs[kParamCount > 0 ? kParamCount : 1] = {"]
    for p in params:
        cpp.append(f"    {{{cstr(p['name'])}, Type::{p['type']}, {p['default']!r}, {p['min']!r}, {p['max']!r}, "
                   f"{cstr(p['unit'])}, {cstr(p['module'])}, {cstr(p['description'])}, "
                   f"{'true' if p['in_flight'] else 'false'}}},")
    if not params:
        cpp.append('    {"", Type::kFloat, 0.0, 0.0, 0.0, "", "", "", false},')
    cpp += ["};", "", "}  // namespace apflight::param", ""]
    for name, text in (("param_table.hpp", "\n".join(hpp)), ("param_table.cpp", "\n".join(cpp))):
        write_if_changed(os.path.join(d, name), text)


if __name__ == "__main__":
    sys.exit(main())
