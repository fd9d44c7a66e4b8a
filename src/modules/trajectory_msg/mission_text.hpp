// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A scenario's YAML text in a mission_request (shared by apflight-gcs and the SITL's replan
// script): reading it from a file and putting it in the message, within its bound.
#include <string>

#include "apflight/msg/mission_request.hpp"

namespace apflight::trajectory_msg {

// The most text a mission_request holds (its array less the NUL).
inline constexpr size_t kMaxMissionText = sizeof(msg::MissionRequest::scenario_yaml) - 1;

// Reads the file; false with *error if it cannot be read, is empty or is too long.
bool read_mission_text(const std::string& path, std::string* text, std::string* error);

// Copies yaml into m (scenario_yaml, text_length); false, m unchanged, if it is too long.
bool set_mission_text(const std::string& yaml, msg::MissionRequest* m);

}  // namespace apflight::trajectory_msg
