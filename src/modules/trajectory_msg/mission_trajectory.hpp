// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The trajectory a controller module flies, as it arrives on the `trajectory` topic, and when
// it is the one to fly: shared by the mpc and baseline_control modules, so that "in a mission",
// the mission clock, the flight phase of a reference time and the point to hold outside a
// mission have one definition.
#include <Eigen/Core>
#include <cstdint>

#include "apflight/msg/commander_status.hpp"
#include "apflight/msg/trajectory.hpp"
#include "trajectory/flight_phases.hpp"
#include "trajectory/poly_trajectory.hpp"

namespace apflight::trajectory_msg {

class MissionTrajectory {
 public:
  // Takes a trajectory message; false, and the previous trajectory kept, if it does not decode.
  bool take(const msg::Trajectory& m);

  const trajectory::PolyTrajectory& trajectory() const { return trajectory_; }
  bool empty() const { return trajectory_.empty(); }

  // The commander flies this trajectory now: a started mission with its id, or a hand-over
  // that continues the commander's trajectory (taken here before the commander adopted it:
  // the two are the same reference up to the hand-over).
  bool active(const msg::CommanderStatus& status) const;

  // This trajectory's time at now_us: seconds since its start (a hand-over's start time, else
  // the mission start; negative before it).
  double mission_time_s(const msg::CommanderStatus& status, uint64_t now_us) const;

  // The direction the trajectory departs in (its first second), so that a hover reference
  // agrees with how the vehicle will leave; false if it departs vertically or is empty.
  bool departure_heading_rad(double* heading_rad) const;

  // trajectory_reference's PHASE_* of reference time t_s (t_s < 0: outside a mission, hover).
  uint8_t phase_at(double t_s) const;

  const trajectory::FlightPhaseTimes& phases() const { return phases_; }

 private:
  trajectory::PolyTrajectory trajectory_;
  trajectory::FlightPhaseTimes phases_;
  uint32_t trajectory_id_ = 0;
  uint32_t continues_id_ = 0;
  uint64_t start_time_us_ = 0;
};

// The point to hold outside a mission: the commander's hold point in NAV_HOLD, else (take-off,
// landing) the current position.
Eigen::Vector3d hold_point_m(const msg::CommanderStatus& status, const Eigen::Vector3d& current_m);

}  // namespace apflight::trajectory_msg
