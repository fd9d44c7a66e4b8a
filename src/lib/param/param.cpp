// SPDX-License-Identifier: BSD-3-Clause
#include "param/param.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace apflight::param {

namespace {

constexpr int kStorage = kParamCount > 0 ? kParamCount : 1;

struct Store {
  Store() { reset(); }
  void reset() {
    for (int i = 0; i < kParamCount; ++i)
      values[i].store(kDefs[i].default_value, std::memory_order_relaxed);
  }
  std::array<std::atomic<double>, kStorage> values{};
  std::atomic<uint32_t> changes{0};
};

Store& store() {
  static Store s;
  return s;
}

bool valid(Id id) {
  return static_cast<int>(id) < kParamCount;
}  // Id is unsigned

SetResult check(const Def& d, double v) {
  if (!std::isfinite(v)) return SetResult::kNotFinite;
  if (d.type != Type::kFloat && v != std::floor(v)) return SetResult::kWrongType;
  if (v < d.min || v > d.max) return SetResult::kOutOfRange;
  return SetResult::kOk;
}

const char* type_name(Type t) {
  return t == Type::kBool ? "bool" : t == Type::kInt32 ? "int32" : "float";
}

// "NAME: out of range (VALUE, allowed MIN .. MAX UNIT)": what a user needs to mend a value.
std::string rejection(const Def& d, SetResult r, const std::string& value_text) {
  std::ostringstream os;
  if (r == SetResult::kNotInFlight) {
    os << d.name << ": " << to_string(r) << " (" << value_text
       << "; only parameters declared in_flight in module.yaml change while airborne)";
    return os.str();
  }
  os << d.name << ": " << to_string(r) << " (" << value_text << ", allowed " << d.min << " .. "
     << d.max;
  if (d.unit != nullptr && d.unit[0] != '\0') os << " " << d.unit;
  if (r == SetResult::kWrongType) os << ", " << type_name(d.type);
  os << ")";
  return os.str();
}

// Parses a scalar for the given type; false if it is not of that type.
bool parse_text(const Def& d, const std::string& s, double* out);

bool parse_value(const Def& d, const YAML::Node& n, double* out) {
  if (!n.IsScalar()) return false;
  return parse_text(d, n.Scalar(), out);
}

bool parse_text(const Def& d, const std::string& s, double* out) {
  if (d.type == Type::kBool) {
    if (s == "true" || s == "1") {
      *out = 1.0;
      return true;
    }
    if (s == "false" || s == "0") {
      *out = 0.0;
      return true;
    }
    return false;
  }
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') return false;
  *out = v;
  return true;
}

}  // namespace

double get(Id id) {
  return valid(id) ? store().values[static_cast<int>(id)].load(std::memory_order_relaxed) : 0.0;
}

const char* to_string(SetResult r) {
  switch (r) {
    case SetResult::kOk: return "ok";
    case SetResult::kUnknown: return "unknown parameter";
    case SetResult::kOutOfRange: return "out of range";
    case SetResult::kWrongType: return "wrong type";
    case SetResult::kNotFinite: return "not a finite number";
    case SetResult::kNotInFlight: return "cannot change in flight";
  }
  return "?";
}

SetResult set(Id id, double value) {
  if (!valid(id)) return SetResult::kUnknown;
  const SetResult r = check(kDefs[static_cast<int>(id)], value);
  if (r != SetResult::kOk) return r;
  store().values[static_cast<int>(id)].store(value, std::memory_order_relaxed);
  store().changes.fetch_add(1, std::memory_order_acq_rel);
  return SetResult::kOk;
}

bool find(std::string_view name, Id* id) {
  for (int i = 0; i < kParamCount; ++i) {
    if (name == kDefs[i].name) {
      *id = static_cast<Id>(i);
      return true;
    }
  }
  return false;
}

const Def* definition(Id id) {
  return valid(id) ? &kDefs[static_cast<int>(id)] : nullptr;
}

uint32_t change_count() {
  return store().changes.load(std::memory_order_acquire);
}

void reset_all_to_defaults() {
  store().reset();
  store().changes.fetch_add(1, std::memory_order_acq_rel);
}

bool set_from_assignment(std::string_view assignment, std::string* error) {
  const auto eq = assignment.find('=');
  const std::string name(assignment.substr(0, eq));
  Id id{};
  if (eq == std::string_view::npos || !find(name, &id)) {
    if (error) {
      *error = eq == std::string_view::npos
                   ? "expected NAME=VALUE, got '" + std::string(assignment) + "'"
                   : "unknown parameter '" + name +
                         "' (the parameters are listed in each module's module.yaml)";
    }
    return false;
  }
  const Def& d = kDefs[static_cast<int>(id)];
  const std::string text(assignment.substr(eq + 1));
  double v = 0.0;
  if (!parse_text(d, text, &v)) {
    if (error) *error = rejection(d, SetResult::kWrongType, text);
    return false;
  }
  const SetResult r = set(id, v);
  if (r != SetResult::kOk && error) *error = rejection(d, r, text);
  return r == SetResult::kOk;
}

SetResult set_at_runtime(Id id, double value, bool airborne, std::string* error) {
  if (!valid(id)) {
    if (error) *error = "unknown parameter";
    return SetResult::kUnknown;
  }
  const Def& d = kDefs[static_cast<int>(id)];
  const SetResult r = airborne && !d.in_flight ? SetResult::kNotInFlight : set(id, value);
  if (r != SetResult::kOk && error) {
    std::ostringstream v;
    v << value;
    *error = rejection(d, r, v.str());
  }
  return r;
}

bool load_string(std::string_view yaml_text, const std::string& origin, std::string* error) {
  auto fail = [&](int line, const std::string& what) {
    if (error) {
      std::ostringstream os;
      os << origin << ":" << line << ": " << what;
      *error = os.str();
    }
    return false;
  };
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    return fail(e.mark.line + 1, std::string("malformed YAML: ") + e.msg);
  }
  if (root.IsNull()) return true;  // an empty file sets nothing
  if (!root.IsMap()) return fail(root.Mark().line + 1, "expected a mapping of NAME: value");
  std::vector<std::pair<Id, double>> pending;
  for (const auto& kv : root) {
    const int line = kv.first.Mark().line + 1;
    if (!kv.first.IsScalar()) return fail(line, "parameter names must be scalars");
    const std::string name = kv.first.Scalar();
    Id id{};
    if (!find(name, &id)) return fail(line, name + ": unknown parameter");
    const Def& d = kDefs[static_cast<int>(id)];
    double v = 0.0;
    if (!parse_value(d, kv.second, &v))
      return fail(line, name + ": wrong type (expected " + type_name(d.type) + ")");
    const SetResult r = check(d, v);
    if (r != SetResult::kOk) return fail(line, rejection(d, r, kv.second.Scalar()));
    pending.emplace_back(id, v);
  }
  for (const auto& [id, v] : pending)
    store().values[static_cast<int>(id)].store(v, std::memory_order_relaxed);
  if (!pending.empty()) store().changes.fetch_add(1, std::memory_order_acq_rel);
  return true;
}

bool load_file(const std::string& path, std::string* error) {
  std::ifstream f(path);
  if (!f) {
    if (error) *error = path + ": cannot open parameter file";
    return false;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return load_string(ss.str(), path, error);
}

}  // namespace apflight::param
