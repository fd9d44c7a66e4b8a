// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// When a trajectory controller module (mpc, baseline_control) computes a command: in the
// navigation states the commander hands to it, and only on a fresh, fully valid state estimate.
#include <cstdint>

#include "apflight/msg/commander_status.hpp"
#include "apflight/msg/vehicle_state.hpp"
#include "time/clock.hpp"

namespace apflight::trajectory_msg {

// Older than this, a state estimate is not used for a command (2.5 MPC periods at 50 Hz).
inline constexpr uint64_t kStateMaxAgeUs = 50000;

// Take-off, hold, mission and landing: the states in which the trajectory controller flies (or,
// in take-off and landing, runs warm beside the hover controller).
inline bool controller_engaged(const msg::CommanderStatus& status) {
  return status.nav_state == msg::CommanderStatus::NAV_TAKEOFF ||
         status.nav_state == msg::CommanderStatus::NAV_HOLD ||
         status.nav_state == msg::CommanderStatus::NAV_MISSION ||
         status.nav_state == msg::CommanderStatus::NAV_LAND;
}

// Attitude, velocity and position valid, and the sample fresh at now_us.
inline bool state_usable(const msg::VehicleState& s, uint64_t now_us) {
  return time::age_us(s.timestamp, now_us) < kStateMaxAgeUs && s.attitude_valid &&
         s.velocity_valid && s.position_valid;
}

}  // namespace apflight::trajectory_msg
