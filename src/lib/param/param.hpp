// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Typed parameters, declared next to their module (module.yaml) and generated into a table.
//
// Values live in a fixed array of atomics: get() is wait-free and safe from any thread, so a
// control loop may read parameters directly (modules still cache them and re-read on
// parameter_update). Board files (YAML, NAME: value) are loaded all-or-nothing at start-up.
#include <cstdint>
#include <string>
#include <string_view>

#include "apflight/param/param_table.hpp"

namespace apflight::param {

double get(Id id);
inline float get_float(Id id) {
  return static_cast<float>(get(id));
}
inline int32_t get_int(Id id) {
  return static_cast<int32_t>(get(id));
}
inline bool get_bool(Id id) {
  return get(id) != 0.0;
}

enum class SetResult : uint8_t {
  kOk,
  kUnknown,
  kOutOfRange,
  kWrongType,
  kNotFinite,
  kNotInFlight,  // a run-time change in the air of a parameter not declared in_flight
};
const char* to_string(SetResult r);

// Validates type and range; the value is left unchanged on any failure.
SetResult set(Id id, double value);
bool find(std::string_view name, Id* id);
// "NAME=VALUE" (a command-line override). On any problem nothing changes, false, and *error
// says what is wrong: the unknown name, or the value with the allowed range, unit and type.
bool set_from_assignment(std::string_view assignment, std::string* error);
// A change at run time (ground station, DDS): as set(), and while airborne a parameter whose
// module.yaml does not declare it in_flight is refused. On refusal *error (if not null) holds
// the same one-line reason set_from_assignment gives, or why it cannot change in flight.
SetResult set_at_runtime(Id id, double value, bool airborne, std::string* error);
const Def* definition(Id id);
// Incremented by every successful change (modules compare it to re-read their cache).
uint32_t change_count();
void reset_all_to_defaults();

// Loads a parameter file: a YAML mapping of NAME: value. All-or-nothing: on any error
// (unknown name, out of range, wrong type, malformed YAML) nothing changes and *error holds
// "<file>:<line>: <NAME>: <problem>" for the first problem.
bool load_file(const std::string& path, std::string* error);
bool load_string(std::string_view yaml_text, const std::string& origin, std::string* error);

}  // namespace apflight::param
