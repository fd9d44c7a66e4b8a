// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The motor commands on the HITL link: HIL_ACTUATOR_CONTROLS carries the four DShot command
// values (0 stop, 48..2047 throttle) the board's dshot_output computed, as exact integers in
// controls[0..3] (the other twelve 0), so the simulated ESCs get what real ones would. mode has
// MAV_MODE_FLAG_SAFETY_ARMED when armed; time_usec echoes the simulator's time of the newest
// sensor sample the board had when it sent them (the simulator measures the round trip with
// it, and the age of the samples a command was computed from).
#include <array>
#include <cstdint>

#include "apflight/mavlink/messages.hpp"
#include "mavlink/mav_enums.hpp"

namespace apflight::hitl {

inline constexpr int kNumMotors = 4;

mavlink::HilActuatorControls encode_actuators(const std::array<uint16_t, kNumMotors>& dshot_values,
                                              bool armed, uint64_t sample_time_us);

struct DecodedActuators {
  bool ok = false;  // false: not a DShot value in some channel (non-finite, fractional, range)
  std::array<uint16_t, kNumMotors> dshot_values{};
  bool armed = false;
  uint64_t sample_time_us = 0;
};

DecodedActuators decode_actuators(const mavlink::HilActuatorControls& m);

}  // namespace apflight::hitl
