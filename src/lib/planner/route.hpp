// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Waypoint routes (path.type waypoints) and the planner's entry point for any scenario.
//
// A route is checked before any optimisation: every point inside the geofence (and the flight
// volume), no two consecutive points closer than kMinLegLength_m, every leg within
// RouteLimits::max_flight_path_angle_deg, every turn passable inside its corridor at its speed
// (min_turn_radius_m), and at most trajectory::kMaxPieces pieces. It is then cut at its holds
// into rest-to-rest segments, each one MINCO problem in the GCOPTER style: the legs are split
// into pieces of about Scenario::piece_duration_s (times from a trapezoidal speed profile that
// slows to each point's speed limit), each intermediate point of a leg is free in a box around
// its initial place oriented along the leg (+- the corridor half-width across and along the
// leg, +- box_half_size_m.z() vertically), as make_problem's corridors are for the shapes, and
// each waypoint is free in a box of its corridor half-width around it. Set-up code (allocates).
#include <string>
#include <vector>

#include "planner/planner.hpp"
#include "planner/scenario.hpp"

namespace apflight::planner {

// Consecutive points closer than this are one point typed twice (a leg shorter than the
// corridor of its end point has no direction worth a turn check).
inline constexpr double kMinLegLength_m = 1.0;
// Largest bound violation (fraction of the bound, 1 kHz check) a plan may keep and be accepted.
inline constexpr double kMaxAcceptedViolationFrac = 0.03;

// One rest-to-rest part of a route, then a hover of hold_after_s at its end (0: none).
struct RouteSegment {
  PlanProblem problem;
  double hold_after_s = 0.0;
  // Speed bound the 1 kHz check holds each piece to (empty: v_max_mps); waypoint speed limits
  // on the pieces that meet at the point (problem.piece_speed_max_mps reaches one further).
  std::vector<double> piece_speed_check_mps;
};

struct RouteBuildResult {
  bool ok = false;
  Refusal refusal = Refusal::kNone;
  std::string error;
  std::vector<RouteSegment> segments;
  int num_pieces = 0;  // trajectory pieces of the whole route, hovers included
};

// Smallest turn radius at speed_mps: the bank limit (V^2 / (g tan bank)) and the body-rate
// limit (V / min omega_max: the turn rate never exceeds the smallest body-rate bound).
double min_turn_radius_m(double speed_mps, const RouteLimits& limits, const PlannerConfig& cfg);

// Checks the route and builds its segments; a shape (circle, figure8, line, hover) is one
// segment from make_problem.
RouteBuildResult make_route(const Scenario& s);

// The planner's entry point: make_route, plan() per segment (the time budget shared by all),
// the hovers between, and the 1 kHz check of the whole trajectory (metrics, check_ms). Refused
// (ok false, refusal and error say why) when a check fails or a bound is violated by more than
// kMaxAcceptedViolationFrac. No topics, no threads: the onboard module calls this.
PlanResult plan_scenario(const Scenario& s);

}  // namespace apflight::planner
