// SPDX-License-Identifier: BSD-3-Clause
#include "planner/replan.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

#include "planner/planner.hpp"
#include "planner/scenario.hpp"

using namespace apflight::planner;

namespace {
Scenario load(const std::string& name, double speed_mps) {
  const char* src = std::getenv("APFLIGHT_SOURCE_DIR");
  ScenarioOverrides ov;
  ov.speed_mps = speed_mps;
  const auto r =
      load_scenario_file(scenario_path(std::string(src ? src : ".") + "/sitl/scenarios", name), ov);
  EXPECT_TRUE(r.ok) << r.error;
  return r.scenario;
}

// The 12 m/s circle, planned from rest; its state in level flight at 8 s.
struct Cruise {
  Scenario scenario = load("circle", 12.0);
  PlanResult plan;
  StartState state;
};
Cruise cruise() {
  Cruise c;
  const auto pb = make_problem(c.scenario);
  EXPECT_TRUE(pb.ok) << pb.error;
  c.plan = plan(pb.problem, c.scenario.planner, false);
  EXPECT_TRUE(c.plan.ok) << c.plan.error;
  c.state = state_at(c.plan.trajectory, 8.0);
  EXPECT_GT(c.state.velocity_mps.norm(), 10.0);  // at cruise speed
  return c;
}

// The new plan starts exactly at the old reference's p, v, a and j (MINCO head conditions).
void expect_continues(const PlanResult& r, const StartState& s) {
  ASSERT_TRUE(r.ok) << r.error;
  const apflight::trajectory::TrajectorySample n = r.trajectory.sample(0.0);
  EXPECT_LT((n.position_m - s.position_m).norm(), 1e-6);
  EXPECT_LT((n.velocity_mps - s.velocity_mps).norm(), 1e-6);
  EXPECT_LT((n.acceleration_mps2 - s.acceleration_mps2).norm(), 1e-6);
  EXPECT_LT((n.jerk_mps3 - s.jerk_mps3).norm(), 1e-5);
  const double t_end = r.trajectory.total_duration_s();
  EXPECT_LT(r.trajectory.velocity(t_end).norm(), 1e-6);  // ends at rest
  EXPECT_LT(r.trajectory.acceleration(t_end).norm(), 1e-6);
}
}  // namespace

TEST(Replan, NewScenarioFromCruiseStateContinuesTheReference) {
  const Cruise c = cruise();
  const Scenario line = load("line", 12.0);
  const auto pb = make_problem_from_state(line, c.state, 40);
  ASSERT_TRUE(pb.ok) << pb.error;
  EXPECT_LE(pb.problem.waypoints_ned_m.size() + 1, 40u);
  const PlanResult r = plan(pb.problem, line.planner);
  expect_continues(r, c.state);
  // Ends at the line's end point, and the bounds hold as for a plan from rest.
  const std::vector<Eigen::Vector3d> path = path_polyline(line);
  EXPECT_LT((r.trajectory.position(r.trajectory.total_duration_s()) - path.back()).norm(), 1e-6);
  EXPECT_LE(r.metrics.max_violation_frac, 0.05);
}

TEST(Replan, GotoFromCruiseStateStopsAtTheTarget) {
  const Cruise c = cruise();
  const Eigen::Vector3d target = c.state.position_m + Eigen::Vector3d(-40.0, 30.0, -5.0);
  const auto pb = make_goto_problem(target, c.state, route_options(c.scenario));
  ASSERT_TRUE(pb.ok) << pb.error;
  const PlanResult r = plan(pb.problem, c.scenario.planner);
  expect_continues(r, c.state);
  EXPECT_LT((r.trajectory.position(r.trajectory.total_duration_s()) - target).norm(), 1e-6);
  EXPECT_LE(r.metrics.max_violation_frac, 0.05);
}

TEST(Replan, TransferLeavesAlongTheVelocityAndArrivesAlongTheGivenDirection) {
  StartState s;
  s.velocity_mps = Eigen::Vector3d(0.0, 10.0, 0.0);
  const Eigen::Vector3d to(30.0, 0.0, 0.0);
  const auto pts = transfer_polyline(s, to, Eigen::Vector3d(-1.0, 0.0, 0.0));
  ASSERT_GT(pts.size(), 100u);
  EXPECT_LT((pts.front() - s.position_m).norm(), 1e-12);
  EXPECT_LT((pts.back() - to).norm(), 1e-12);
  EXPECT_GT((pts[1] - pts[0]).normalized().y(), 0.99);
  EXPECT_LT((pts.back() - pts[pts.size() - 2]).normalized().x(), -0.99);
  for (size_t i = 1; i < pts.size(); ++i) EXPECT_LE((pts[i] - pts[i - 1]).norm(), 0.1 + 1e-9);
}

TEST(Replan, RejectsBadTargetsAndRoutesOutsideTheFlightVolume) {
  StartState s;
  RouteOptions o;
  EXPECT_FALSE(
      make_goto_problem(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0), s, o).ok);
  o.flight_volume = box_polytope(Eigen::Vector3d(-10, -10, -20), Eigen::Vector3d(10, 10, 0));
  const auto r = make_goto_problem(Eigen::Vector3d(50, 0, -10), s, o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("flight volume"), std::string::npos);
  // A non-finite start state is refused by the planner, not flown.
  PlanProblem p;
  p.end_ned_m = Eigen::Vector3d(5, 0, 0);
  p.start_velocity_mps = Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0, 0);
  EXPECT_FALSE(plan(p, PlannerConfig{}).ok);
}
