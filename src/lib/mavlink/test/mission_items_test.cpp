// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mavlink/mav_enums.hpp"
#include "mavlink/mission_items.hpp"
#include "planner/scenario.hpp"

using namespace apflight::mavlink;

namespace {

const Home kHome{47.39, 8.54, 400.0};
constexpr double kEarthRadius_m = 6371000.0;
constexpr double kPi = 3.14159265358979323846;

// An item at north/east metres from home, height above home (small offsets: flat earth).
MissionItemInt point(uint16_t command, double north_m, double east_m, float height_m) {
  MissionItemInt it;
  it.command = command;
  it.frame = kFrameGlobalRelativeAltInt;
  const double lat = kHome.latitude_deg + north_m / kEarthRadius_m * 180.0 / kPi;
  const double lon =
      kHome.longitude_deg +
      east_m / (kEarthRadius_m * std::cos(kHome.latitude_deg * kPi / 180.0)) * 180.0 / kPi;
  it.x = static_cast<int32_t>(std::lround(lat * 1e7));
  it.y = static_cast<int32_t>(std::lround(lon * 1e7));
  it.z = height_m;
  return it;
}

MissionItemInt command(uint16_t cmd, float p1 = 0, float p2 = 0, float z = 0) {
  MissionItemInt it;
  it.command = cmd;
  it.frame = cmd == kCmdNavTakeoff ? kFrameGlobalRelativeAltInt : kFrameMission;
  it.param1 = p1;
  it.param2 = p2;
  it.z = z;
  return it;
}

apflight::planner::Scenario parse(const MissionConversion& c) {
  EXPECT_TRUE(c.ok) << c.reason;
  const auto r = apflight::planner::parse_scenario_yaml(c.scenario_yaml);
  EXPECT_TRUE(r.ok) << r.error << "\n" << c.scenario_yaml;
  return r.scenario;
}

}  // namespace

TEST(MissionItems, WaypointRouteWithTakeoffHoldSpeedAndLand) {
  std::vector<MissionItemInt> items = {
      command(kCmdNavTakeoff, 0, 0, 10),
      command(kCmdDoChangeSpeed, 1, 9),  // cruise 9 m/s
      point(kCmdNavWaypoint, 60, 0, 12),
      command(kCmdDoChangeSpeed, 1, 6),  // the points after: 6 m/s
      point(kCmdNavWaypoint, 60, 50, 14),
      point(kCmdNavLoiterTime, 20, 50, 14),
  };
  items[2].param2 = 4;  // acceptance radius: the corridor half-width
  items[4].param1 = 3;  // hold time
  items[5].param1 = 5;
  MissionItemInt land = command(kCmdNavLand);
  items.push_back(land);
  const MissionConversion c = mission_to_scenario(items.data(), items.size(), kHome);
  const apflight::planner::Scenario s = parse(c);
  EXPECT_TRUE(c.land_at_end);
  EXPECT_NEAR(s.start_ned_m.z(), -10.0, 1e-9);
  EXPECT_NEAR(s.speed_mps, 9.0, 1e-9);
  ASSERT_EQ(s.path.waypoints.size(), 3U);
  const auto& w = s.path.waypoints;
  EXPECT_NEAR(w[0].position_ned_m.x(), 60.0, 0.05);
  EXPECT_NEAR(w[0].position_ned_m.y(), 0.0, 0.05);
  EXPECT_NEAR(w[0].position_ned_m.z(), -12.0, 1e-3);
  EXPECT_NEAR(*w[0].corridor_half_width_m, 4.0, 1e-9);
  EXPECT_FALSE(w[0].speed_mps.has_value());
  EXPECT_NEAR(w[1].position_ned_m.y(), 50.0, 0.05);
  EXPECT_NEAR(w[1].hold_s, 3.0, 1e-9);
  EXPECT_NEAR(*w[1].speed_mps, 6.0, 1e-9);
  EXPECT_NEAR(w[2].position_ned_m.x(), 20.0, 0.05);
  EXPECT_NEAR(w[2].hold_s, 5.0, 1e-9);
}

TEST(MissionItems, WithoutTakeoffStartsAboveHomeAtTheFirstPointsHeight) {
  MissionItemInt a = point(kCmdNavWaypoint, 50, 0, 15);
  a.frame = kFrameGlobalInt;  // altitude above sea level
  a.z = 415;
  const MissionItemInt items[] = {a, point(kCmdNavWaypoint, 100, 0, 15)};
  const MissionConversion c = mission_to_scenario(items, 2, kHome);
  const apflight::planner::Scenario s = parse(c);
  EXPECT_FALSE(c.land_at_end);
  EXPECT_NEAR(s.start_ned_m.z(), -15.0, 1e-6);
  EXPECT_NEAR(s.speed_mps, kDefaultMissionSpeed_mps, 1e-9);
  EXPECT_NEAR(s.path.waypoints[0].position_ned_m.z(), -15.0, 1e-3);
  // NAV_LAND with a position: a last point at the previous height.
  const MissionItemInt with_land[] = {items[0], point(kCmdNavLand, 100, 30, 0)};
  const apflight::planner::Scenario l = parse(mission_to_scenario(with_land, 2, kHome));
  ASSERT_EQ(l.path.waypoints.size(), 2U);
  EXPECT_NEAR(l.path.waypoints[1].position_ned_m.y(), 30.0, 0.05);
  EXPECT_NEAR(l.path.waypoints[1].position_ned_m.z(), -15.0, 1e-3);
}

TEST(MissionItems, BadItemsAreRefusedWithTheResultAndTheItem) {
  struct Case {
    std::vector<MissionItemInt> items;
    uint8_t result;
    int bad_item;
  };
  MissionItemInt local = point(kCmdNavWaypoint, 10, 0, 10);
  local.frame = 1;  // MAV_FRAME_LOCAL_NED
  MissionItemInt bad_lat = point(kCmdNavWaypoint, 10, 0, 10);
  bad_lat.x = 910000000;
  MissionItemInt bad_alt = point(kCmdNavWaypoint, 10, 0, 10);
  bad_alt.z = NAN;
  MissionItemInt bad_hold = point(kCmdNavWaypoint, 10, 0, 10);
  bad_hold.param1 = -1;
  MissionItemInt bad_radius = point(kCmdNavWaypoint, 10, 0, 10);
  bad_radius.param2 = NAN;
  const MissionItemInt wp = point(kCmdNavWaypoint, 10, 0, 10);
  const std::vector<Case> cases = {
      {{wp, command(kCmdNavLoiterUnlim)}, kMissionUnsupported, 1},
      {{local}, kMissionUnsupportedFrame, 0},
      {{wp, bad_lat}, kMissionInvalidParam1 + 4, 1},
      {{bad_alt}, kMissionInvalidParam1 + 6, 0},
      {{bad_hold}, kMissionInvalidParam1, 0},
      {{bad_radius}, kMissionInvalidParam1 + 1, 0},
      {{wp, command(kCmdDoChangeSpeed, 1, 90)}, kMissionInvalidParam1 + 1, 1},
      {{wp, command(kCmdNavTakeoff, 0, 0, 10)}, kMissionInvalid, 1},
      {{command(kCmdNavTakeoff, 0, 0, -5), wp}, kMissionInvalidParam1 + 6, 0},
      {{wp, command(kCmdNavLand), wp}, kMissionInvalid, 2},
      {{command(kCmdNavLand)}, kMissionInvalid, 0},
      {{command(kCmdNavTakeoff, 0, 0, 10)}, kMissionInvalid, -1},
      {{}, kMissionInvalid, -1},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& k = cases[i];
    const MissionConversion c = mission_to_scenario(k.items.data(), k.items.size(), kHome);
    EXPECT_FALSE(c.ok) << "case " << i;
    EXPECT_EQ(c.result, k.result) << "case " << i << ": " << c.reason;
    EXPECT_EQ(c.bad_item, k.bad_item) << "case " << i << ": " << c.reason;
    EXPECT_FALSE(c.reason.empty());
    EXPECT_TRUE(c.scenario_yaml.empty());
  }
}

TEST(MissionItems, UploadedInTheAirTheRouteStartsAtTheHoverPoint) {
  const MissionItemInt wp = point(kCmdNavWaypoint, 45, 5, 10);
  MissionItemInt land_here = point(kCmdNavLand, 45, 5, 0);  // at the last point: no new point
  const MissionItemInt items[] = {command(kCmdNavTakeoff, 0, 0, 10), wp, land_here};
  const MissionConversion c =
      mission_to_scenario(items, 3, kHome, Eigen::Vector3d(15.0, 5.0, -10.0));
  const apflight::planner::Scenario s = parse(c);
  EXPECT_TRUE(c.land_at_end);
  EXPECT_NEAR(s.start_ned_m.x(), 15.0, 1e-9);
  EXPECT_NEAR(s.start_ned_m.y(), 5.0, 1e-9);
  EXPECT_NEAR(s.start_ned_m.z(), -10.0, 1e-9);
  EXPECT_EQ(s.path.waypoints.size(), 1U);
}

TEST(MissionItems, AWaypointScenarioUploadedAsItemsComesBackAsTheSameRoute) {
  const char* yaml =
      "name: route\nstart_ned_m: [0, 0, -10]\nspeed_mps: 12\npath:\n  type: waypoints\n"
      "  waypoints:\n"
      "    - {ned_m: [60, 0, -12], speed_mps: 8, corridor_half_width_m: 4}\n"
      "    - {ned_m: [60, 50, -14], hold_s: 3}\n"
      "    - {ned_m: [20, 50, -14]}\n";
  const auto loaded = apflight::planner::parse_scenario_yaml(yaml);
  ASSERT_TRUE(loaded.ok) << loaded.error;
  MissionItemInt items[16];
  const std::size_t n = scenario_to_mission_items(loaded.scenario, kHome, items, 16);
  // Cruise speed, 8 m/s for the first point, back to cruise, then the three points.
  ASSERT_EQ(n, 6U);
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(items[i].seq, i);
  EXPECT_EQ(items[0].command, kCmdDoChangeSpeed);
  EXPECT_FLOAT_EQ(items[0].param2, 12.0F);
  EXPECT_FLOAT_EQ(items[1].param2, 8.0F);
  EXPECT_FLOAT_EQ(items[3].param2, 12.0F);
  // Uploaded while holding at the start, it converts back to the route it came from (within the
  // 1e-7 deg of MISSION_ITEM_INT, about a centimetre).
  const MissionConversion c = mission_to_scenario(items, n, kHome, loaded.scenario.start_ned_m);
  const apflight::planner::Scenario back = parse(c);
  ASSERT_EQ(back.path.waypoints.size(), 3U);
  EXPECT_DOUBLE_EQ(back.speed_mps, 12.0);
  for (int i = 0; i < 3; ++i) {
    const auto& a = loaded.scenario.path.waypoints[static_cast<std::size_t>(i)];
    const auto& b = back.path.waypoints[static_cast<std::size_t>(i)];
    EXPECT_LT((a.position_ned_m - b.position_ned_m).norm(), 0.02) << i;
    EXPECT_DOUBLE_EQ(a.hold_s, b.hold_s) << i;
    EXPECT_DOUBLE_EQ(a.speed_mps.value_or(12.0), b.speed_mps.value_or(12.0)) << i;
  }
  ASSERT_TRUE(back.path.waypoints[0].corridor_half_width_m.has_value());
  EXPECT_DOUBLE_EQ(*back.path.waypoints[0].corridor_half_width_m, 4.0);
  // Too few slots, or not a route: nothing.
  EXPECT_EQ(scenario_to_mission_items(loaded.scenario, kHome, items, 5), 0U);
  apflight::planner::Scenario hover;
  EXPECT_EQ(scenario_to_mission_items(hover, kHome, items, 16), 0U);
}
