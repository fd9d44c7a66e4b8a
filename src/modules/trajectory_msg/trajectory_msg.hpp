// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Conversion between the planner's PolyTrajectory and the `trajectory` bus message (shared by
// the MPC module, the SITL operator, and the DDS bridge).
#include <cstdint>

#include "apflight/msg/trajectory.hpp"
#include "trajectory/poly_trajectory.hpp"

namespace apflight::trajectory_msg {

// Fills m (all 64 slots; unused ones zero). False if t is empty or has more than 64 pieces.
bool to_message(const trajectory::PolyTrajectory& t, uint32_t trajectory_id, uint64_t timestamp_us,
                msg::Trajectory* m);
// Rebuilds the trajectory; returns kNone or the first problem (bad piece count, non-finite
// coefficients, durations out of range) with t left empty.
trajectory::TrajectoryError from_message(const msg::Trajectory& m, trajectory::PolyTrajectory* t);

}  // namespace apflight::trajectory_msg
