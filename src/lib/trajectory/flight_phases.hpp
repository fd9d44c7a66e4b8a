// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Phases of a full-envelope trajectory: forward transition from rest until the speed first
// reaches `fraction` of its peak, backward transition after it last leaves it, level flight
// between. One definition for the planner metrics, the MPC's reference phase and the SITL
// metrics.
#include "trajectory/poly_trajectory.hpp"

namespace apflight::trajectory {

struct FlightPhaseTimes {
  double forward_end_s = 0.0;     // trajectory time of the end of the forward transition
  double backward_start_s = 0.0;  // trajectory time of the start of the backward transition
  double peak_speed_mps = 0.0;
};

enum class FlightPhase : uint8_t {
  kHover = 0,
  kForwardTransition = 1,
  kLevel = 2,
  kBackwardTransition = 3
};

// Samples the speed every step_s (set-up code: call once per trajectory).
FlightPhaseTimes flight_phase_times(const PolyTrajectory& t, double fraction = 0.9,
                                    double step_s = 0.005);

// Phase at trajectory time t_s; kHover before 0 and after the end, or for a trajectory that
// never moves faster than 1 m/s.
FlightPhase flight_phase_at(const FlightPhaseTimes& p, double total_s, double t_s);

}  // namespace apflight::trajectory
