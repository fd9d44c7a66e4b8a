// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/param_protocol.hpp"

#include <algorithm>
#include <cstring>
#include <string_view>

#include "mavlink/mav_enums.hpp"

namespace apflight::mavlink {

namespace {

uint8_t wire_type(const param::Def& d) {
  return d.type == param::Type::kFloat ? kParamTypeReal32 : kParamTypeInt32;
}

}  // namespace

ParamValue param_value(param::Id id) {
  ParamValue m;
  const param::Def* d = param::definition(id);
  if (d == nullptr) return m;
  // A 16-character name fills the field without a NUL, as MAVLink defines param_id.
  std::memcpy(m.param_id, d->name, std::min(std::strlen(d->name), sizeof(m.param_id)));
  m.param_type = wire_type(*d);
  if (d->type == param::Type::kFloat) {
    m.param_value = param::get_float(id);
  } else {
    const int32_t v = param::get_int(id);
    std::memcpy(&m.param_value, &v, sizeof(v));
  }
  m.param_count = static_cast<uint16_t>(param::kParamCount);
  m.param_index = static_cast<uint16_t>(id);
  return m;
}

bool find_param(const char (&param_id)[16], param::Id* id) {
  std::size_t n = 0;
  while (n < sizeof(param_id) && param_id[n] != '\0') ++n;
  return param::find(std::string_view(param_id, n), id);
}

bool value_of_set(const ParamSet& m, const param::Def& d, double* value, std::string* error) {
  if (m.param_type != wire_type(d)) {
    *error = std::string(d.name) + ": wrong type (param_type " + std::to_string(m.param_type) +
             ", expected " + std::to_string(wire_type(d)) + ")";
    return false;
  }
  if (d.type == param::Type::kFloat) {
    *value = static_cast<double>(m.param_value);
  } else {
    int32_t v = 0;
    std::memcpy(&v, &m.param_value, sizeof(v));
    *value = v;
  }
  return true;
}

}  // namespace apflight::mavlink
