// SPDX-License-Identifier: BSD-3-Clause
#include "mission_planner/mission_planner.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "planner/replan.hpp"

using namespace apflight;
using mission_planner::ActiveReference;
using mission_planner::MissionPlanner;
using mission_planner::Request;
using mission_planner::RequestKind;

namespace {
std::string scenario_text(const std::string& name) {
  const char* src = std::getenv("APFLIGHT_SOURCE_DIR");
  std::ifstream f(std::string(src ? src : ".") + "/sitl/scenarios/" + name + ".yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_FALSE(ss.str().empty()) << name;
  return ss.str();
}
Request mission(const std::string& name) {
  Request r;
  r.kind = RequestKind::kMission;
  r.scenario_yaml = scenario_text(name);
  return r;
}
const Eigen::Vector3d kHold(0.0, 0.0, -10.0);

// A planner without the wall-clock budget: how long a plan takes on the machine running the tests
// (sanitizers, qemu) is not what these tests check; RefusesAPlanOverItsTimeBudget checks the
// budget.
MissionPlanner untimed_planner() {
  MissionPlanner mp;
  mission_planner::Limits lim;
  lim.max_plan_ms = 1e9;
  mp.set_limits(lim);
  return mp;
}
}  // namespace

TEST(MissionPlanner, PlansAMissionOnTheGroundFromRest) {
  MissionPlanner mp = untimed_planner();
  const auto out = mp.plan(mission("circle"), ActiveReference{}, kHold);
  ASSERT_TRUE(out.ok) << out.reason;
  EXPECT_EQ(out.handover_s, 0.0);
  EXPECT_GT(out.plan_ms, 0.0);
  EXPECT_LT(out.trajectory.velocity(0.0).norm(), 1e-9);
  EXPECT_GT(out.trajectory.total_duration_s(), 10.0);
}

TEST(MissionPlanner, RefusesWhatItCannotParseOrPlanWithTheReason) {
  MissionPlanner mp = untimed_planner();
  Request bad;
  bad.scenario_yaml = "name: x\npath: {type: spiral}\n";
  auto out = mp.plan(bad, ActiveReference{}, kHold);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.reason.find("scenario:"), std::string::npos) << out.reason;
  bad.scenario_yaml = "{{{";
  EXPECT_FALSE(mp.plan(bad, ActiveReference{}, kHold).ok);
  Request ret;
  ret.kind = RequestKind::kReturn;
  out = mp.plan(ret, ActiveReference{}, kHold);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.reason.find("home"), std::string::npos);
  Request go;
  go.kind = RequestKind::kGoto;
  go.target_ned_m = Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, -10.0);
  EXPECT_FALSE(mp.plan(go, ActiveReference{}, kHold).ok);
  EXPECT_FALSE(mp.plan(mission("circle"), ActiveReference{},
                       Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0))
                   .ok);
}

TEST(MissionPlanner, RefusesAPlanOverItsTimeBudget) {
  MissionPlanner mp;
  mission_planner::Limits lim;
  lim.max_plan_ms = 1e-3;  // no optimisation is this fast
  mp.set_limits(lim);
  const auto out = mp.plan(mission("circle"), ActiveReference{}, kHold);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.reason.find("ms allowed"), std::string::npos) << out.reason;
}

TEST(MissionPlanner, ReplanInFlightKeepsTheReferenceUpToTheHandOver) {
  MissionPlanner mp = untimed_planner();
  const auto first = mp.plan(mission("circle"), ActiveReference{}, kHold);
  ASSERT_TRUE(first.ok) << first.reason;
  ActiveReference active{&first.trajectory, 7.5, 8.0};
  const auto out = mp.plan(mission("line"), active, kHold);
  ASSERT_TRUE(out.ok) << out.reason;
  EXPECT_NEAR(out.handover_s, 0.5, 1e-12);
  // Identical to the old reference from now to the hand-over ...
  for (double t = 0.0; t <= 0.5; t += 0.01) {
    EXPECT_LT((out.trajectory.position(t) - first.trajectory.position(7.5 + t)).norm(), 1e-9);
  }
  // ... and continuous in p, v, a across it.
  const double h = out.handover_s;
  const auto old_s = first.trajectory.sample(8.0);
  const auto before = out.trajectory.sample(h - 1e-9);
  const auto after = out.trajectory.sample(h + 1e-9);
  EXPECT_LT((after.position_m - old_s.position_m).norm(), 1e-6);
  EXPECT_LT((after.velocity_mps - old_s.velocity_mps).norm(), 1e-5);
  EXPECT_LT((after.acceleration_mps2 - old_s.acceleration_mps2).norm(), 1e-4);
  EXPECT_LT((after.acceleration_mps2 - before.acceleration_mps2).norm(), 1e-4);
  EXPECT_LE(out.metrics.max_violation_frac, 0.05);
}

TEST(MissionPlanner, GotoAndReturnInFlight) {
  MissionPlanner mp = untimed_planner();
  const auto first = mp.plan(mission("circle"), ActiveReference{}, kHold);
  ASSERT_TRUE(first.ok) << first.reason;
  mp.set_home(first.trajectory.position(0.0));
  ActiveReference active{&first.trajectory, 5.0, 5.3};
  Request go;
  go.kind = RequestKind::kGoto;
  go.target_ned_m = Eigen::Vector3d(60.0, 20.0, -15.0);
  auto out = mp.plan(go, active, kHold);
  ASSERT_TRUE(out.ok) << out.reason;
  const double end = out.trajectory.total_duration_s();
  EXPECT_LT((out.trajectory.position(end) - go.target_ned_m).norm(), 1e-6);
  Request ret;
  ret.kind = RequestKind::kReturn;
  out = mp.plan(ret, active, kHold);
  ASSERT_TRUE(out.ok) << out.reason;
  EXPECT_LT(
      (out.trajectory.position(out.trajectory.total_duration_s()) - first.trajectory.position(0.0))
          .norm(),
      1e-6);
  // A hand-over after the mission's end is refused.
  const double total = first.trajectory.total_duration_s();
  ActiveReference over{&first.trajectory, total, total + 0.3};
  out = mp.plan(go, over, kHold);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.reason.find("ends before"), std::string::npos);
}

// A waypoint route uploaded on the ground is planned whole (its hold included), with the route's
// own checks; in flight a route with a hold is refused with the reason, and so is a bad route.
TEST(MissionPlanner, WaypointRoutesOnTheGroundAndInFlight) {
  MissionPlanner mp = untimed_planner();
  const auto ground = mp.plan(mission("waypoints"), ActiveReference{}, kHold);
  ASSERT_TRUE(ground.ok) << ground.reason;
  EXPECT_LT(ground.trajectory.velocity(0.0).norm(), 1e-9);
  const double end_s = ground.trajectory.total_duration_s();
  EXPECT_LT(ground.trajectory.velocity(end_s).norm(), 1e-6);

  ActiveReference active{&ground.trajectory, 5.0, 5.5};
  const auto in_flight = mp.plan(mission("waypoints"), active, kHold);
  EXPECT_FALSE(in_flight.ok);
  EXPECT_NE(in_flight.reason.find("hold"), std::string::npos) << in_flight.reason;

  Request repeated = mission("waypoints");
  repeated.scenario_yaml =
      "name: twice\nstart_ned_m: [0.0, 0.0, -10.0]\npath:\n  type: waypoints\n  waypoints:\n    - "
      "{ned_m: [30.0, 0.0, -10.0]}\n"
      "    - {ned_m: [30.0, 0.0, -10.0]}\n";
  const auto bad = mp.plan(repeated, ActiveReference{}, kHold);
  EXPECT_FALSE(bad.ok);
  EXPECT_FALSE(bad.reason.empty());
}
