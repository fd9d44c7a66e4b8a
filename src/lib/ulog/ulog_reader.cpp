// SPDX-License-Identifier: BSD-3-Clause
#include "ulog/ulog_reader.hpp"

#include <cstring>

namespace apflight::ulog {

namespace {

std::size_t primitive_size(const std::string& t) {
  if (t == "int8_t" || t == "uint8_t" || t == "bool" || t == "char") return 1;
  if (t == "int16_t" || t == "uint16_t") return 2;
  if (t == "int32_t" || t == "uint32_t" || t == "float") return 4;
  if (t == "int64_t" || t == "uint64_t" || t == "double") return 8;
  return 0;
}

template <class T>
T load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

double to_double(const std::string& t, const uint8_t* p) {
  if (t == "int8_t") return load<int8_t>(p);
  if (t == "uint8_t" || t == "bool" || t == "char") return load<uint8_t>(p);
  if (t == "int16_t") return load<int16_t>(p);
  if (t == "uint16_t") return load<uint16_t>(p);
  if (t == "int32_t") return load<int32_t>(p);
  if (t == "uint32_t") return load<uint32_t>(p);
  if (t == "float") return static_cast<double>(load<float>(p));
  if (t == "int64_t") return static_cast<double>(load<int64_t>(p));
  if (t == "uint64_t") return static_cast<double>(load<uint64_t>(p));
  if (t == "double") return load<double>(p);
  return 0.0;
}

// "type[N] name" or "type name" -> field; false if malformed.
bool parse_field(const std::string& decl, Field* f) {
  const auto sp = decl.find(' ');
  if (sp == std::string::npos || sp == 0 || sp + 1 >= decl.size()) return false;
  std::string type = decl.substr(0, sp);
  f->name = decl.substr(sp + 1);
  f->array_size = 0;
  const auto br = type.find('[');
  if (br != std::string::npos) {
    if (type.back() != ']' || br + 2 > type.size() - 1) return false;
    const std::string n = type.substr(br + 1, type.size() - br - 2);
    if (n.empty() || n.size() > 6 || n.find_first_not_of("0123456789") != std::string::npos)
      return false;
    f->array_size = std::stoi(n);
    if (f->array_size <= 0) return false;
    type = type.substr(0, br);
  }
  f->type = type;
  f->elem_size = primitive_size(type);
  return f->elem_size != 0 && !f->name.empty();
}

}  // namespace

int Format::field_index(const std::string& n) const {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

double Reader::value(const DataRecord& r, const Field& f, int k) const {
  const std::size_t off = f.offset + static_cast<std::size_t>(k) * f.elem_size;
  if (k < 0 || (f.array_size == 0 && k != 0) || (f.array_size > 0 && k >= f.array_size) ||
      off + f.elem_size > r.size) {
    return 0.0;
  }
  return to_double(f.type, buf_ + r.offset + off);
}

bool Reader::parse(const uint8_t* data, std::size_t size, std::string* error) {
  auto fail = [&](std::size_t at, const std::string& what) {
    if (error) *error = "ulog: at byte " + std::to_string(at) + ": " + what;
    return false;
  };
  buf_ = data;
  size_ = size;
  static constexpr uint8_t kMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
  if (size < 16 || std::memcmp(data, kMagic, 7) != 0) return fail(0, "not a ULog file (bad magic)");
  start_us_ = load<uint64_t>(data + 8);
  std::size_t pos = 16;
  while (pos < size) {
    if (size - pos < 3) return fail(pos, "truncated message header");
    const uint16_t msg_size = load<uint16_t>(data + pos);
    const uint8_t type = data[pos + 2];
    const std::size_t body = pos + 3;
    if (size - body < msg_size)
      return fail(pos, "truncated message (size " + std::to_string(msg_size) + ")");
    const uint8_t* p = data + body;
    switch (type) {
      case 'B':
        if (msg_size < 40) return fail(pos, "short flag bits message");
        for (int i = 0; i < 8; ++i) {
          // incompatible flags other than 'appended data' (bit 0 of byte 0) make the file
          // unreadable
          if ((i == 0 ? (p[8] & ~1u) : p[8 + i]) != 0)
            return fail(pos, "unknown incompatible flags");
        }
        break;
      case 'F': {
        const std::string s(reinterpret_cast<const char*>(p), msg_size);
        const auto colon = s.find(':');
        if (colon == std::string::npos || colon == 0) return fail(pos, "format without a name");
        Format fmt;
        fmt.name = s.substr(0, colon);
        std::size_t start = colon + 1, offset = 0;
        while (start < s.size()) {
          const auto semi = s.find(';', start);
          if (semi == std::string::npos) return fail(pos, "format field without ';'");
          Field f;
          if (!parse_field(s.substr(start, semi - start), &f)) {
            return fail(pos, "unsupported or malformed field '" + s.substr(start, semi - start) +
                                 "' in " + fmt.name);
          }
          f.offset = offset;
          offset += f.elem_size * static_cast<std::size_t>(f.array_size ? f.array_size : 1);
          fmt.fields.push_back(std::move(f));
          start = semi + 1;
        }
        if (fmt.fields.empty() || fmt.fields[0].name != "timestamp" ||
            fmt.fields[0].type != "uint64_t") {
          return fail(pos, "format " + fmt.name + " does not start with uint64_t timestamp");
        }
        fmt.size = offset;
        formats_[fmt.name] = std::move(fmt);
        break;
      }
      case 'I':
      case 'P': {
        if (msg_size < 1 || p[0] + 1u > msg_size) return fail(pos, "bad key length");
        const std::string key(reinterpret_cast<const char*>(p + 1), p[0]);
        const std::size_t vlen = msg_size - 1u - p[0];
        const auto sp = key.find(' ');
        if (sp == std::string::npos) return fail(pos, "key without type");
        const std::string ktype = key.substr(0, sp), kname = key.substr(sp + 1);
        if (type == 'I') {
          info_[kname] = std::string(reinterpret_cast<const char*>(p + 1 + p[0]), vlen);
        } else {
          if (ktype == "float" && vlen == 4) {
            params_[kname] = static_cast<double>(load<float>(p + 1 + p[0]));
          } else if (ktype == "int32_t" && vlen == 4) {
            params_[kname] = load<int32_t>(p + 1 + p[0]);
          } else {
            return fail(pos, "parameter " + kname + " of unsupported type " + ktype);
          }
        }
        break;
      }
      case 'A': {
        if (msg_size < 4) return fail(pos, "short add-logged message");
        Subscription sub;
        sub.multi_id = p[0];
        const uint16_t id = load<uint16_t>(p + 1);
        sub.message_name.assign(reinterpret_cast<const char*>(p + 3), msg_size - 3u);
        auto it = formats_.find(sub.message_name);
        if (it == formats_.end())
          return fail(pos, "subscription to undefined format " + sub.message_name);
        sub.format = &it->second;
        subs_[id] = sub;
        break;
      }
      case 'R': break;
      case 'D': {
        if (msg_size < 2) return fail(pos, "short data message");
        const uint16_t id = load<uint16_t>(p);
        auto it = subs_.find(id);
        if (it == subs_.end()) return fail(pos, "data for unknown msg_id " + std::to_string(id));
        if (msg_size - 2u < it->second.format->size) {
          return fail(pos, "data message shorter than format " + it->second.message_name);
        }
        data_.push_back({id, body + 2, static_cast<std::size_t>(msg_size - 2u)});
        break;
      }
      case 'L': {
        if (msg_size < 9) return fail(pos, "short logging message");
        logs_.push_back({p[0], load<uint64_t>(p + 1),
                         std::string(reinterpret_cast<const char*>(p + 9), msg_size - 9u)});
        break;
      }
      case 'O': ++dropouts_; break;
      default: break;  // 'S' sync, 'M' multi info, 'Q', 'C' and future types: skip
    }
    pos = body + msg_size;
  }
  return true;
}

}  // namespace apflight::ulog
