// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The answers to the offboard link's parameter requests, from the parameter table: plain
// functions of a request, so that the module only moves them between topics.
#include <cstdint>

#include "apflight/msg/topics.hpp"
#include "param/param.hpp"

namespace apflight::param_server {

// A parameter's value and definition as a reply to the request of that sequence (accepted).
msg::ParameterValue describe(param::Id id, uint32_t sequence, uint64_t now_us);

// Answers a GET or SET (a LIST is the module's: one describe() per parameter). A SET is applied
// at run time (param::set_at_runtime); *changed says whether a value changed.
msg::ParameterValue answer(const msg::ParameterRequest& request, bool airborne, uint64_t now_us,
                           bool* changed);

}  // namespace apflight::param_server
