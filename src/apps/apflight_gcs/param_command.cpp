// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_gcs/param_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <thread>
#include <vector>

namespace apflight::gcs {

namespace {

using msg::ParameterRequest;
using msg::ParameterValue;

// Requests by index in flight at once when a list is completed: within the bridge's inbound
// budget (DDS_CMD_RATE, 50 per second by default) over the time they take to answer.
constexpr int kRefillWindow = 8;
constexpr uint64_t kListQuietUs = 300000;  // no value for this long: the stream has ended

struct Outcome {
  bool answered = false;
  bool by_bridge = false;  // refused by the bridge before the parameter table saw it
  ParameterValue value{};
  std::string bridge_text;
};

// Polls until the answer to `sequence` arrives (or the bridge refuses it) or timeout_s.
Outcome wait_value(GcsLink& link, uint32_t sequence, double timeout_s) {
  Outcome o;
  const uint64_t until = monotonic_us() + static_cast<uint64_t>(timeout_s * 1e6);
  while (!o.answered && monotonic_us() < until) {
    link.poll([&](const Received& r) {
      if (r.entry->id != msg::TopicId::parameter_value) return;
      const auto* v = static_cast<const ParameterValue*>(r.data);
      if (v->sequence != sequence) return;
      o.value = *v;
      o.answered = true;
    });
    if (!o.answered && link.refused_by_bridge(sequence, &o.bridge_text))
      o.answered = o.by_bridge = true;
    if (!o.answered) {
      link.heartbeat();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  return o;
}

std::string text(const char* field, std::size_t size) {
  return std::string(field, strnlen(field, size));
}

std::string value_text(const ParameterValue& v) {
  char buf[64];
  if (v.type == ParameterValue::TYPE_FLOAT) {
    std::snprintf(buf, sizeof(buf), "%.9g", v.value);
  } else {
    std::snprintf(buf, sizeof(buf), "%.0f", v.value);
  }
  std::string s = buf;
  const std::string unit = text(v.unit, sizeof(v.unit));
  return unit.empty() ? s : s + " " + unit;
}

const char* type_name(uint8_t type) {
  return type == ParameterValue::TYPE_BOOL    ? "bool"
         : type == ParameterValue::TYPE_INT32 ? "int32"
                                              : "float";
}

// "NAME = VALUE UNIT (type, MIN .. MAX, in flight: yes)"
void print_definition(const ParameterValue& v) {
  std::printf("%s = %s (%s, %.9g .. %.9g, in flight: %s)\n", text(v.name, sizeof(v.name)).c_str(),
              value_text(v).c_str(), type_name(v.type), v.min, v.max, v.in_flight ? "yes" : "no");
}

int no_answer(const char* what, double timeout_s) {
  std::printf("%s: no answer within %.1f s\n", what, timeout_s);
  return 1;
}

int refused(const char* what, const Outcome& o) {
  std::printf("%s: REFUSED (%s)\n", what,
              o.by_bridge ? o.bridge_text.c_str()
                          : text(o.value.reason_text, sizeof(o.value.reason_text)).c_str());
  return 1;
}

bool name_fits(const std::string& name) {
  return !name.empty() && name.size() < sizeof(ParameterRequest{}.name);
}

int bad_name(const std::string& name) {
  std::fprintf(stderr, "apflight-gcs: parameter name '%s': 1 to %zu characters\n", name.c_str(),
               sizeof(ParameterRequest{}.name) - 1);
  return 2;
}

}  // namespace

int param_get(GcsLink& link, const std::string& name, double timeout_s) {
  if (!name_fits(name)) return bad_name(name);
  const uint32_t seq = link.send_parameter_request(ParameterRequest::KIND_GET, name);
  if (seq == 0) return std::printf("param get: DDS write failed\n"), 1;
  const Outcome o = wait_value(link, seq, timeout_s);
  if (!o.answered) return no_answer("param get", timeout_s);
  if (o.by_bridge || o.value.result != ParameterValue::RESULT_ACCEPTED)
    return refused("param get", o);
  print_definition(o.value);
  return 0;
}

int param_set(GcsLink& link, const std::string& name, const std::string& value_text_in,
              double timeout_s) {
  if (!name_fits(name)) return bad_name(name);
  char* end = nullptr;
  const double value = std::strtod(value_text_in.c_str(), &end);
  if (value_text_in.empty() || *end != '\0' || !std::isfinite(value)) {
    std::fprintf(stderr, "apflight-gcs: parameter value '%s' is not a finite number\n",
                 value_text_in.c_str());
    return 2;
  }
  const uint32_t seq = link.send_parameter_request(ParameterRequest::KIND_SET, name, 0, value);
  if (seq == 0) return std::printf("param set: DDS write failed\n"), 1;
  const Outcome o = wait_value(link, seq, timeout_s);
  if (!o.answered) return no_answer("param set", timeout_s);
  if (o.by_bridge || o.value.result != ParameterValue::RESULT_ACCEPTED)
    return refused("param set", o);
  std::printf("param set: accepted (%s = %s)\n", text(o.value.name, sizeof(o.value.name)).c_str(),
              value_text(o.value).c_str());
  return 0;
}

namespace {

// Collects the list stream of `sequence` into *values until it has gone quiet.
void collect_list(GcsLink& link, uint32_t sequence, uint64_t until,
                  std::vector<std::optional<ParameterValue>>* values) {
  uint64_t last_us = monotonic_us();
  std::size_t have = 0;
  while (monotonic_us() < until && monotonic_us() - last_us < kListQuietUs &&
         (values->empty() || have < values->size())) {
    link.poll([&](const Received& r) {
      if (r.entry->id != msg::TopicId::parameter_value) return;
      const auto* v = static_cast<const ParameterValue*>(r.data);
      if (v->sequence != sequence || v->result != ParameterValue::RESULT_ACCEPTED) return;
      if (values->empty()) values->resize(v->count);
      if (v->index < values->size() && !(*values)[v->index]) {
        (*values)[v->index] = *v;
        ++have;
      }
      last_us = monotonic_us();
    });
    link.heartbeat();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// Asks by index, a window at a time, for the values the stream did not bring.
bool fill_gaps(GcsLink& link, uint64_t until, std::vector<std::optional<ParameterValue>>* values) {
  for (std::size_t i = 0; i < values->size() && monotonic_us() < until;) {
    std::vector<std::pair<std::size_t, uint32_t>> asked;
    for (; i < values->size() && asked.size() < kRefillWindow; ++i) {
      if ((*values)[i]) continue;
      const uint32_t seq =
          link.send_parameter_request(ParameterRequest::KIND_GET, "", static_cast<uint16_t>(i));
      if (seq != 0) asked.emplace_back(i, seq);
    }
    for (const auto& [index, seq] : asked) {
      const double left_s = static_cast<double>(until - std::min(until, monotonic_us())) * 1e-6;
      const Outcome o = wait_value(link, seq, left_s);
      if (o.answered && !o.by_bridge && o.value.result == ParameterValue::RESULT_ACCEPTED)
        (*values)[index] = o.value;
    }
  }
  for (const auto& v : *values) {
    if (!v) return false;
  }
  return true;
}

}  // namespace

int param_list(GcsLink& link, double timeout_s) {
  const uint64_t until = monotonic_us() + static_cast<uint64_t>(timeout_s * 1e6);
  const uint64_t start_us = monotonic_us();
  const uint32_t seq = link.send_parameter_request(ParameterRequest::KIND_LIST, "");
  if (seq == 0) return std::printf("param list: DDS write failed\n"), 1;
  std::vector<std::optional<ParameterValue>> values;
  collect_list(link, seq, until, &values);
  if (values.empty()) {
    std::string why;
    if (link.refused_by_bridge(seq, &why))
      return std::printf("param list: REFUSED (%s)\n", why.c_str()), 1;
    return no_answer("param list", timeout_s);
  }
  std::size_t streamed = 0;
  for (const auto& v : values) streamed += v ? 1 : 0;
  const bool complete = fill_gaps(link, until, &values);
  std::size_t have = 0;
  for (const auto& v : values) {
    if (!v) continue;
    ++have;
    std::printf("%-16s %s\n", text(v->name, sizeof(v->name)).c_str(), value_text(*v).c_str());
  }
  const double took_s = static_cast<double>(monotonic_us() - start_us) * 1e-6;
  std::printf("param list: %zu of %zu parameters (%zu streamed, %zu asked again) in %.2f s\n", have,
              values.size(), streamed, have - streamed, took_s);
  return complete ? 0 : 1;
}

}  // namespace apflight::gcs
