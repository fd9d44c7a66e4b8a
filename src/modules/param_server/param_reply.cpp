// SPDX-License-Identifier: BSD-3-Clause
#include "param_server/param_reply.hpp"

#include <cstdio>
#include <cstring>
#include <string>

namespace apflight::param_server {

namespace {

using msg::ParameterRequest;
using msg::ParameterValue;
using param::SetResult;

// The reply codes are the parameter table's SetResult values.
static_assert(ParameterValue::RESULT_ACCEPTED == static_cast<int>(SetResult::kOk));
static_assert(ParameterValue::RESULT_UNKNOWN == static_cast<int>(SetResult::kUnknown));
static_assert(ParameterValue::RESULT_OUT_OF_RANGE == static_cast<int>(SetResult::kOutOfRange));
static_assert(ParameterValue::RESULT_WRONG_TYPE == static_cast<int>(SetResult::kWrongType));
static_assert(ParameterValue::RESULT_NOT_FINITE == static_cast<int>(SetResult::kNotFinite));
static_assert(ParameterValue::RESULT_NOT_IN_FLIGHT == static_cast<int>(SetResult::kNotInFlight));
static_assert(ParameterValue::TYPE_FLOAT == static_cast<int>(param::Type::kFloat));
static_assert(ParameterValue::TYPE_INT32 == static_cast<int>(param::Type::kInt32));
static_assert(ParameterValue::TYPE_BOOL == static_cast<int>(param::Type::kBool));
static_assert(sizeof(ParameterRequest{}.name) == sizeof(ParameterValue{}.name));

template <std::size_t N>
void copy_text(char (&to)[N], const char* from) {
  std::snprintf(to, N, "%s", from != nullptr ? from : "");
}

ParameterValue unknown(const ParameterRequest& r, uint64_t now_us) {
  ParameterValue v{};
  v.timestamp = now_us;
  v.sequence = r.sequence;
  v.count = static_cast<uint16_t>(param::kParamCount);
  v.index = v.count;  // no parameter has it
  v.result = ParameterValue::RESULT_UNKNOWN;
  char name[sizeof(r.name)];
  std::memcpy(name, r.name, sizeof(name));
  name[sizeof(name) - 1] = '\0';
  copy_text(v.name, name);
  if (name[0] != '\0') {
    std::snprintf(v.reason_text, sizeof(v.reason_text), "unknown parameter '%s'", name);
  } else {
    std::snprintf(v.reason_text, sizeof(v.reason_text), "no parameter at index %u (%d parameters)",
                  r.index, param::kParamCount);
  }
  return v;
}

}  // namespace

ParameterValue describe(param::Id id, uint32_t sequence, uint64_t now_us) {
  const param::Def& d = *param::definition(id);
  ParameterValue v{};
  v.timestamp = now_us;
  v.value = param::get(id);
  v.min = d.min;
  v.max = d.max;
  v.sequence = sequence;
  v.index = static_cast<uint16_t>(id);
  v.count = static_cast<uint16_t>(param::kParamCount);
  v.result = ParameterValue::RESULT_ACCEPTED;
  v.type = static_cast<uint8_t>(d.type);
  v.in_flight = d.in_flight;
  copy_text(v.name, d.name);
  copy_text(v.unit, d.unit);
  return v;
}

ParameterValue answer(const ParameterRequest& r, bool airborne, uint64_t now_us, bool* changed) {
  *changed = false;
  char name[sizeof(r.name)];
  std::memcpy(name, r.name, sizeof(name));
  name[sizeof(name) - 1] = '\0';
  param::Id id{};
  const bool found = name[0] != '\0'
                         ? param::find(name, &id)
                         : r.kind == ParameterRequest::KIND_GET && r.index < param::kParamCount;
  if (!found) return unknown(r, now_us);
  if (name[0] == '\0') id = static_cast<param::Id>(r.index);
  if (r.kind != ParameterRequest::KIND_SET) return describe(id, r.sequence, now_us);
  std::string error;
  const SetResult result = param::set_at_runtime(id, r.value, airborne, &error);
  ParameterValue v = describe(id, r.sequence, now_us);  // the value it has now
  v.result = static_cast<uint8_t>(result);
  copy_text(v.reason_text, error.c_str());
  *changed = result == SetResult::kOk;
  return v;
}

}  // namespace apflight::param_server
