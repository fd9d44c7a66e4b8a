// SPDX-License-Identifier: BSD-3-Clause
// Waypoint routes: the checks that refuse a route (one test per reason) and the threading of the
// planned trajectory through the points, inside their corridors.
#include "planner/route.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

using namespace apflight::planner;

namespace {

std::string scenario_dir() {
  const char* src = std::getenv("APFLIGHT_SOURCE_DIR");
  return std::string(src ? src : ".") + "/sitl/scenarios";
}

// Start at 10 m, cruise 12 m/s, the given waypoint list (YAML flow entries) and extra keys.
Scenario route(const std::string& waypoints, const std::string& extra = "") {
  const std::string yaml =
      "name: r\nstart_ned_m: [0, 0, -10]\nspeed_mps: 12\n"
      "path:\n  type: waypoints\n  waypoints:\n" +
      waypoints + extra;
  const ScenarioLoadResult r = parse_scenario_yaml(yaml);
  EXPECT_TRUE(r.ok) << r.error << "\n" << yaml;
  return r.scenario;
}

void expect_refused(const Scenario& s, Refusal why, const std::string& needle) {
  const PlanResult r = plan_scenario(s);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.refusal, why) << to_string(r.refusal) << ": " << r.error;
  EXPECT_NE(r.error.find(needle), std::string::npos) << r.error;
  EXPECT_TRUE(r.trajectory.empty());
}

// A 90 deg turn at 80 m: the route the turn and threading tests vary.
const char* kRightTurn =
    "    - ned_m: [80, 0, -10]\n"
    "      corridor_half_width_m: 4\n"
    "      speed_mps: SPEED\n"
    "    - ned_m: [80, 60, -10]\n";

std::string right_turn(const std::string& speed) {
  std::string s = kRightTurn;
  s.replace(s.find("SPEED"), 5, speed);
  return s;
}

// Distance from p to the segment a-b.
double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double f = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + f * ab)).norm();
}

}  // namespace

TEST(Route, RefusesAPointOutsideTheGeofence) {
  expect_refused(route("    - ned_m: [100, 0, -150]\n"), Refusal::kOutOfBounds,
                 "waypoint 1 (line 7) is at height 150.0 m");
  expect_refused(route("    - ned_m: [100, 0, -10]\n", "geofence: {max_distance_m: 50}\n"),
                 Refusal::kOutOfBounds, "geofence.max_distance_m is 50");
  expect_refused(route("    - ned_m: [100, 0, -1]\n"), Refusal::kOutOfBounds, "height 1.0 m");
}

TEST(Route, RefusesRepeatedPoints) {
  expect_refused(route("    - ned_m: [60, 0, -10]\n    - ned_m: [60, 0.5, -10]\n"),
                 Refusal::kRepeatedPoint, "waypoint 2 (line 8) repeats the point before it");
  expect_refused(route("    - ned_m: [0, 0, -10]\n"), Refusal::kRepeatedPoint, "waypoint 1");
}

TEST(Route, RefusesATurnTighterThanTheSpeedAllowsAndAcceptsItSlower) {
  // 90 deg at 12 m/s: radius 21 m at 35 deg bank, 8.7 m from the corner; the corridor is 4 m.
  const RouteBuildResult fast = make_route(route(right_turn("12")));
  EXPECT_EQ(fast.refusal, Refusal::kTurnTooTight) << fast.error;
  EXPECT_NE(fast.error.find("90 deg turn at 12.0 m/s passes 8.7 m"), std::string::npos)
      << fast.error;
  EXPECT_NE(fast.error.find("speed_mps <= 8.1"), std::string::npos) << fast.error;
  const RouteBuildResult slow = make_route(route(right_turn("8")));
  EXPECT_TRUE(slow.ok) << slow.error;
  // A hover at the corner takes any turn.
  const RouteBuildResult hold =
      make_route(route("    - ned_m: [80, 0, -10]\n      hold_s: 2\n    - ned_m: [80, 60, -10]\n"));
  EXPECT_TRUE(hold.ok) << hold.error;
  EXPECT_EQ(hold.segments.size(), 2u);
}

TEST(Route, TurnRadiusFollowsBankAndRateLimits) {
  const RouteLimits limits;
  PlannerConfig cfg;
  // Bank: 12^2 / (g tan 35 deg) = 20.97 m; rate: 12 / 1.5 = 8 m.
  EXPECT_NEAR(min_turn_radius_m(12.0, limits, cfg), 20.97, 0.01);
  // At 2 m/s the body-rate bound binds: 2 / 1.5 m (the bank alone allows 0.58 m).
  EXPECT_NEAR(min_turn_radius_m(2.0, limits, cfg), 2.0 / 1.5, 1e-9);
}

TEST(Route, RefusesAClimbBeyondTheLimit) {
  // 20 m over 60 m: 18.4 deg > 15 deg.
  expect_refused(route("    - ned_m: [60, 0, -30]\n"), Refusal::kClimbTooSteep,
                 "the leg to waypoint 1 (line 7) climbs at 18.4 deg");
  expect_refused(route("    - ned_m: [60, 0, -30]\n", "planner: {max_flight_path_angle_deg: 10}\n"),
                 Refusal::kClimbTooSteep, "max_flight_path_angle_deg is 10");
  EXPECT_TRUE(make_route(route("    - ned_m: [80, 0, -30]\n")).ok);  // 14.0 deg
}

TEST(Route, RefusesARouteOfMoreThan64Pieces) {
  // 1200 m straight north in 10 legs at 12 m/s: 7 pieces of about 1.5 s per leg.
  std::string wps;
  for (int i = 1; i <= 10; ++i) wps += "    - ned_m: [" + std::to_string(120 * i) + ", 0, -10]\n";
  expect_refused(route(wps, "geofence: {max_distance_m: 2000}\n"), Refusal::kTooManyPieces,
                 "a trajectory carries at most 64");
}

TEST(Route, RefusesAPlanThatViolatesABoundByMoreThan3Percent) {
  // Three L-BFGS iterations leave the sharp corner of the initial guess in the trajectory.
  expect_refused(route(right_turn("8"), "planner: {lbfgs: {max_iterations: 3}}\n"),
                 Refusal::kConstraintViolation, "bound exceeded by");
}

TEST(Route, RefusesAPlanOverItsTimeBudget) {
  // mission10 takes tens of ms of CPU: far past 1 ms on any clock resolution.
  ScenarioLoadResult loaded = load_scenario_file(scenario_path(scenario_dir(), "mission10"));
  ASSERT_TRUE(loaded.ok) << loaded.error;
  loaded.scenario.planner.time_budget_ms = 1.0;
  expect_refused(loaded.scenario, Refusal::kTimeBudget, "CPU-time budget of 1 ms");
}

TEST(Route, ThreadsMission10ThroughItsCorridors) {
  ScenarioLoadResult loaded = load_scenario_file(scenario_path(scenario_dir(), "mission10"));
  ASSERT_TRUE(loaded.ok) << loaded.error;
  Scenario s = loaded.scenario;
  s.planner.time_budget_ms = 0.0;  // no wall-clock dependence in a test
  const PlanResult r = plan_scenario(s);
  ASSERT_TRUE(r.ok) << to_string(r.refusal) << ": " << r.error;
  EXPECT_LE(r.metrics.max_violation_frac, kMaxAcceptedViolationFrac);
  EXPECT_LE(r.trajectory.num_pieces(), 64);
  const auto& traj = r.trajectory;
  const double total_s = traj.total_duration_s();
  // Rest to rest, from the start to the last point.
  EXPECT_LT((traj.position(0.0) - s.start_ned_m).norm(), 1e-9);
  EXPECT_LT((traj.position(total_s) - s.path.waypoints.back().position_ned_m).norm(), 1e-9);
  EXPECT_LT(traj.sample(total_s).velocity_mps.norm(), 1e-6);
  // Every waypoint's corridor box is visited (1 kHz samples: <= 12 mm apart).
  std::vector<Eigen::Vector3d> route_pts{s.start_ned_m};
  for (const auto& w : s.path.waypoints) route_pts.push_back(w.position_ned_m);
  for (size_t i = 0; i < s.path.waypoints.size(); ++i) {
    const auto& w = s.path.waypoints[i];
    const double hw = w.corridor_half_width_m.value_or(s.corridor_half_size_m.x());
    const Eigen::Vector3d half(hw, hw, s.corridor_half_size_m.z());
    const HPolytope box = box_polytope(w.position_ned_m - half, w.position_ned_m + half);
    bool visited = false;
    for (double t = 0.0; t <= total_s && !visited; t += 1e-3)
      visited = contains(box, traj.position(t), 0.02);
    EXPECT_TRUE(visited) << "waypoint " << i + 1;
  }
  // Between the points the trajectory stays near the route: within the widest corridor of the
  // legs at hand plus the 0.5 m vertical half-height, sampled every 10 ms.
  double worst_m = 0.0;
  for (double t = 0.0; t <= total_s; t += 0.01) {
    const Eigen::Vector3d p = traj.position(t);
    double d = std::numeric_limits<double>::infinity();
    for (size_t i = 1; i < route_pts.size(); ++i)
      d = std::min(d, distance_to_segment(p, route_pts[i - 1], route_pts[i]));
    worst_m = std::max(worst_m, d);
  }
  EXPECT_LE(worst_m, 5.0 + 0.5) << "farthest from the route";
  // Continuity of position to jerk at every piece boundary (the planner's C^3 spline and the
  // hovers): compare the end of each piece with the start of the next.
  for (int i = 0; i + 1 < traj.num_pieces(); ++i) {
    const auto& c0 = traj.piece(i).coeffs;
    const auto& c1 = traj.piece(i + 1).coeffs;
    for (int order = 0; order <= 3; ++order) {
      const Eigen::Vector3d a =
          apflight::trajectory::evaluate_piece(c0, traj.piece(i).duration_s, order);
      const Eigen::Vector3d b = apflight::trajectory::evaluate_piece(c1, 0.0, order);
      EXPECT_LT((a - b).norm(), 1e-6 * (1.0 + a.norm())) << "piece " << i << " order " << order;
    }
  }
  // The climb stays within the flight-path-angle limit while flying (above 3 m/s).
  double gamma_max_deg = 0.0;
  for (double t = 0.0; t <= total_s; t += 0.01) {
    const Eigen::Vector3d v = traj.sample(t).velocity_mps;
    if (v.norm() < 3.0) continue;
    gamma_max_deg =
        std::max(gamma_max_deg, std::atan2(std::abs(v.z()), v.head<2>().norm()) * 180.0 / M_PI);
  }
  EXPECT_LE(gamma_max_deg, s.route_limits.max_flight_path_angle_deg);
}

TEST(Route, SpeedLimitHoldsThroughThePointOnly) {
  Scenario s = route(right_turn("6"));
  s.planner.time_budget_ms = 0.0;
  const PlanResult r = plan_scenario(s);
  ASSERT_TRUE(r.ok) << r.error;
  // The speed where the trajectory passes the corner, and the fastest on the legs.
  const Eigen::Vector3d corner(80, 0, -10);
  double closest_m = 1e9, speed_at_corner = 0.0;
  for (double t = 0.0; t <= r.trajectory.total_duration_s(); t += 1e-3) {
    const double d = (r.trajectory.position(t) - corner).norm();
    if (d < closest_m) {
      closest_m = d;
      speed_at_corner = r.trajectory.sample(t).velocity_mps.norm();
    }
  }
  EXPECT_LE(speed_at_corner, 6.0 * (1.0 + kMaxAcceptedViolationFrac));
  EXPECT_LE(r.metrics.speed.frac, kMaxAcceptedViolationFrac);
  EXPECT_GT(r.metrics.peak_speed_mps, 9.0);  // the 80 m and 60 m legs are flown faster
}

TEST(Route, HoldHoversAtThePoint) {
  Scenario s = route("    - ned_m: [60, 0, -10]\n      hold_s: 3\n    - ned_m: [60, 50, -12]\n");
  s.planner.time_budget_ms = 0.0;
  const PlanResult r = plan_scenario(s);
  ASSERT_TRUE(r.ok) << r.error;
  // Find the hover piece: constant at the hold point for 3 s.
  double t = 0.0;
  bool found = false;
  for (int i = 0; i < r.trajectory.num_pieces(); ++i) {
    const auto& piece = r.trajectory.piece(i);
    if (std::abs(piece.duration_s - 3.0) < 1e-12 &&
        (r.trajectory.position(t + 1.5) - Eigen::Vector3d(60, 0, -10)).norm() < 1e-9 &&
        r.trajectory.sample(t + 1.5).velocity_mps.norm() < 1e-12)
      found = true;
    t += piece.duration_s;
  }
  EXPECT_TRUE(found);
}

TEST(Route, ShapesPlanThroughTheSameEntryPoint) {
  ScenarioLoadResult loaded = load_scenario_file(scenario_path(scenario_dir(), "line"));
  ASSERT_TRUE(loaded.ok) << loaded.error;
  const RouteBuildResult rb = make_route(loaded.scenario);
  ASSERT_TRUE(rb.ok) << rb.error;
  ASSERT_EQ(rb.segments.size(), 1u);
  const PlanResult r = plan_scenario(loaded.scenario);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.trajectory.num_pieces(), rb.num_pieces);
}
