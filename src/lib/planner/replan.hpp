// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Planning from a moving start: the problem of a replan in flight. The new trajectory starts
// at the state (p, v, a, j) of the reference it takes over from, follows a transfer curve to
// the route and ends at rest. Set-up code (allocates), for the planner's own thread.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "planner/corridor.hpp"
#include "planner/planner.hpp"
#include "planner/scenario.hpp"
#include "trajectory/poly_trajectory.hpp"

namespace apflight::planner {

struct StartState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk_mps3 = Eigen::Vector3d::Zero();
};

// The state of trajectory t at time t_s (clamped to the trajectory).
StartState state_at(const trajectory::PolyTrajectory& t, double t_s);

// How a route is cut into waypoints and corridors (from a scenario: route_options()).
struct RouteOptions {
  double speed_mps = 10.0;
  double accel_mps2 = 3.0;  // of the initial time allocation (a fraction of the planner bounds)
  double decel_mps2 = 3.0;
  double piece_duration_s = 1.5;
  int max_pieces = trajectory::kMaxPieces;
  Eigen::Vector3d corridor_half_size_m{2.0, 2.0, 0.5};
  // The first transfer_length_m of the route (the transfer curve, only a guess of the way
  // there) get wider corridors, so that the optimiser finds its own turn.
  double transfer_length_m = 0.0;
  Eigen::Vector3d transfer_corridor_half_size_m{8.0, 8.0, 2.0};
  std::optional<HPolytope> flight_volume;
};
RouteOptions route_options(const Scenario& s);

// The curve the initial guess follows from the start state to `to`: a cubic Hermite curve
// leaving along the start velocity (along to - from when slower than 0.5 m/s) and arriving
// along arrive_dir (a unit vector, or zero for "along to - from"). Spacing <= 0.1 m; both
// ends included; one point when from and to coincide.
std::vector<Eigen::Vector3d> transfer_polyline(const StartState& start, const Eigen::Vector3d& to,
                                               const Eigen::Vector3d& arrive_dir);

// The problem along a dense route polyline (route.front() = start.position_m) ending at rest
// at route.back(): waypoints where a speed profile leaving at |start velocity| puts the
// vehicle at equal time steps of about piece_duration_s, a corridor box around each.
ProblemBuildResult make_problem_along(const std::vector<Eigen::Vector3d>& route,
                                      const StartState& start, const RouteOptions& o);

// A new scenario in flight: the transfer from the start state to the scenario's path, then the
// whole path (as make_problem plans it from rest).
ProblemBuildResult make_problem_from_state(const Scenario& s, const StartState& start,
                                           int max_pieces);

// Fly to target and stop there (goto, return).
ProblemBuildResult make_goto_problem(const Eigen::Vector3d& target_ned_m, const StartState& start,
                                     const RouteOptions& o);

}  // namespace apflight::planner
