// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// MAVLink commands (COMMAND_LONG, COMMAND_INT) translated into the vehicle's actions, or the
// MAV_RESULT with which they are refused before reaching the vehicle.
#include <Eigen/Core>
#include <cstdint>

#include "apflight/mavlink/messages.hpp"
#include "mavlink/telemetry.hpp"

namespace apflight::mavlink {

// kReturn and kGoto are planned by the onboard planner (mission_request), the others are the
// commander's.
enum class Action : uint8_t {
  kArm,
  kDisarm,
  kTakeoff,
  kLand,
  kHold,
  kMissionStart,
  kReturn,
  kGoto
};

struct Translation {
  bool ok = false;
  Action action = Action::kHold;
  bool force = false;             // kDisarm: the kill switch (disarm in flight)
  double takeoff_height_m = 0.0;  // kTakeoff: above the take-off point; 0 the default
  Eigen::Vector3d goto_ned_m = Eigen::Vector3d::Zero();  // kGoto: about home [m]
  uint8_t result = 0;                                    // MAV_RESULT when !ok
  const char* reason = "";                               // why, when !ok
};

// The parameters of COMMAND_LONG; altitude_frame_relative: param7 is above home (COMMAND_INT
// in a relative frame) instead of above mean sea level (COMMAND_LONG).
Translation translate(uint16_t command, const float (&params)[7], bool altitude_frame_relative,
                      const Home& home);
Translation translate(const CommandLong& c, const Home& home);
Translation translate(const CommandInt& c, const Home& home);

}  // namespace apflight::mavlink
