// SPDX-License-Identifier: BSD-3-Clause
#include "planner/scenario.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

using namespace apflight::planner;

namespace {
std::string scenario_dir() {
  const char* src = std::getenv("APFLIGHT_SOURCE_DIR");
  return std::string(src ? src : ".") + "/sitl/scenarios";
}
std::string read(const std::string& name) {
  std::ifstream f(scenario_path(scenario_dir(), name));
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
const char* kMinimal = R"(
name: t
start_ned_m: [0, 0, -10]
speed_mps: 8
path: {type: line, length_m: 40}
)";
void expect_error(const std::string& yaml, const std::string& needle,
                  const ScenarioOverrides& ov = {}) {
  const auto r = parse_scenario_yaml(yaml, ov);
  EXPECT_FALSE(r.ok) << yaml;
  EXPECT_NE(r.error.find(needle), std::string::npos) << "error: " << r.error;
}
}  // namespace

TEST(Scenario, ShippedScenariosLoadAndBuild) {
  for (const char* name : {"circle", "figure8", "line", "transition_fast", "hover"}) {
    const auto r = load_scenario_file(scenario_path(scenario_dir(), name));
    ASSERT_TRUE(r.ok) << name << ": " << r.error;
    EXPECT_EQ(r.scenario.name, name);
    EXPECT_LT(r.scenario.start_ned_m.z(), 0.0) << "start above ground";
    const auto p = make_problem(r.scenario);
    ASSERT_TRUE(p.ok) << p.error;
    EXPECT_EQ(p.problem.waypoints_ned_m.size(), p.problem.corridors.size());
    EXPECT_TRUE(p.problem.start_ned_m.isApprox(r.scenario.start_ned_m));
  }
}

TEST(Scenario, OverridesAndDefaults) {
  ScenarioOverrides ov;
  ov.speed_mps = 14.0;
  ov.radius_m = 40.0;
  const auto r = parse_scenario_yaml(read("circle"), ov);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(r.scenario.speed_mps, 14.0);
  EXPECT_DOUBLE_EQ(r.scenario.planner.v_max_mps, 14.0);
  EXPECT_DOUBLE_EQ(r.scenario.path.radius_m, 40.0);
  const auto m = parse_scenario_yaml(kMinimal);
  ASSERT_TRUE(m.ok) << m.error;
  EXPECT_DOUBLE_EQ(m.scenario.planner.omega_max_radps.y(), 2.5);
  EXPECT_NEAR(m.scenario.planner.flatness.phi.phi33, -0.0941, 1e-4);
}

TEST(Scenario, PathGeometry) {
  auto r = parse_scenario_yaml(read("circle"));
  ASSERT_TRUE(r.ok);
  auto pts = path_polyline(r.scenario);
  double len = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
  EXPECT_NEAR(len, 2 * M_PI * 25.0, 0.05);
  EXPECT_LT((pts.back() - pts.front()).norm(), 1e-9);
  // Right turn heading north: the centre is 25 m east of the start.
  EXPECT_NEAR(pts[pts.size() / 2].y(), 50.0, 1e-3);
  r = parse_scenario_yaml(read("figure8"));
  ASSERT_TRUE(r.ok);
  pts = path_polyline(r.scenario);
  len = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
  EXPECT_NEAR(len, 4 * M_PI * 25.0, 0.1);  // two full circles
  EXPECT_LT((pts.back() - pts.front()).norm(), 1e-9);
  // First lobe east of the start (right turn), second lobe west.
  EXPECT_NEAR(pts[pts.size() / 4].y(), 50.0, 1e-2);
  EXPECT_NEAR(pts[3 * pts.size() / 4].y(), -50.0, 1e-2);
}

TEST(Scenario, RejectsBadFiles) {
  const std::string base = kMinimal;
  EXPECT_TRUE(parse_scenario_yaml(base).ok);
  expect_error(base + "colour: red\n", "unknown key 'colour'");
  expect_error("name: t\nstart_ned_m: [0,0,-10]\npath: {type: line, lenght_m: 3}\n",
               "unknown key 'lenght_m'");
  expect_error(base + "planner: {a_max: 3}\n", "unknown key 'a_max'");
  expect_error("name: t\nstart_ned_m: [0,0,-10]\nspeed_mps: -3\npath: {type: line}\n",
               "speed_mps must be positive");
  ScenarioOverrides neg;
  neg.speed_mps = -1.0;
  expect_error(base, "speed_mps must be positive", neg);
  ScenarioOverrides nan_speed;
  nan_speed.speed_mps = std::numeric_limits<double>::quiet_NaN();
  expect_error(base, "finite", nan_speed);
  ScenarioOverrides bad_radius;
  bad_radius.radius_m = 0.0;
  expect_error(base, "radius_m must be positive", bad_radius);
  expect_error("name: t\nstart_ned_m: [0,.nan,-10]\npath: {type: line}\n", "finite");
  expect_error("name: t\nstart_ned_m: [0,0,-10]\nspeed_mps: .inf\npath: {type: line}\n", "finite");
  expect_error("name: t\nstart_ned_m: [0,0]\npath: {type: line}\n", "3 numbers");
  expect_error("name: t\npath: {type: line}\n", "start_ned_m");
  expect_error("name: t\nstart_ned_m: [0,0,-10]\npath: {type: spiral}\n", "path.type");
  expect_error("name: t\nstart_ned_m: [0,0,-10]\nspeed_mps: fast\npath: {type: line}\n", "number");
  expect_error(base + "corridor: {flight_volume: {A: [[0,0,1]], b: [-20]}}\n",
               "excludes the start");
  expect_error(base + "corridor: {box_half_size_m: [1, -1, 1]}\n", "box_half_size_m");
  expect_error(base + "planner: {samples_per_piece: 2.5}\n", "samples_per_piece");
  expect_error(base + "planner: {omega_max_radps: [1, 0, 1]}\n", "omega_max_radps");
  expect_error(base + "planner: {lbfgs: {max_iterations: 0}}\n", "max_iterations");
  expect_error("name: [unclosed\n", "YAML");
  // Paths longer than kMaxPathLength_m are rejected before they are sampled (a fuzz find: a
  // 2.5e10 m figure-8 radius overflowed the int point count).
  expect_error("name: t\nstart_ned_m: [0,0,-10]\npath: {type: figure8, radius_m: 2.5e10}\n",
               "m long");
  expect_error(
      "name: t\nstart_ned_m: [0,0,-10]\npath: {type: figure8, radius_m: 20, "
      "laps: 1e300}\n",
      "m long");
  expect_error(
      "name: t\nstart_ned_m: [0,0,-10]\npath: {type: circle, radius_m: 100, "
      "laps: 40}\n",
      "m long");
  expect_error("name: t\nstart_ned_m: [0,0,-10]\npath: {type: line, length_m: 3e4}\n", "m long");
  EXPECT_TRUE(parse_scenario_yaml("name: t\nstart_ned_m: [0,0,-10]\npath: {type: line, "
                                  "length_m: 1.9e4}\n")
                  .ok);
  EXPECT_FALSE(load_scenario_file("/nonexistent/x.yaml").ok);
  // A flight volume that contains the start but cuts the path: rejected when building.
  const auto r = parse_scenario_yaml(base + "corridor: {flight_volume: {A: [[1,0,0]], b: [20]}}\n");
  ASSERT_TRUE(r.ok) << r.error;
  const auto p = make_problem(r.scenario);
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.error.find("excludes"), std::string::npos);
}

// Top-level wind_ned_mps: optional (default zero), three finite numbers, magnitude <= 30 m/s.
TEST(Scenario, WindForecastKey) {
  const std::string base = kMinimal;
  const auto still = parse_scenario_yaml(base);
  ASSERT_TRUE(still.ok) << still.error;
  EXPECT_TRUE(still.scenario.planner.wind_ned_mps.isZero());
  const auto windy = parse_scenario_yaml(base + "wind_ned_mps: [0, 4, -0.5]\n");
  ASSERT_TRUE(windy.ok) << windy.error;
  EXPECT_EQ(windy.scenario.planner.wind_ned_mps, Eigen::Vector3d(0, 4, -0.5));
  EXPECT_DOUBLE_EQ(windy.scenario.planner.v_max_mps, 8.0);  // V_max stays the ground speed
  EXPECT_TRUE(parse_scenario_yaml(base + "wind_ned_mps: [0, -30, 0]\n").ok);  // at the limit
  expect_error(base + "wind_ned_mps: [18, 18, 18]\n",
               "wind_ned_mps magnitude 31.1769 m/s exceeds 30 m/s");
  expect_error(base + "wind_ned_mps: [0, 30.5, 0]\n", "exceeds 30 m/s");
  expect_error(base + "wind_ned_mps: [0, .nan, 0]\n", "wind_ned_mps[1] must be finite");
  expect_error(base + "wind_ned_mps: [-.inf, 0, 0]\n", "wind_ned_mps[0] must be finite");
  expect_error(base + "wind_ned_mps: [0, 4]\n", "wind_ned_mps must be a list of 3 numbers");
  expect_error(base + "wind_ned_mps: [0, 4, 0, 0]\n", "wind_ned_mps must be a list of 3 numbers");
  expect_error(base + "wind_ned_mps: 4\n", "wind_ned_mps must be a list of 3 numbers");
  expect_error(base + "wind_ned_mps: [0, east, 0]\n", "wind_ned_mps[1] must be a number");
  // A top-level key, not a planner parameter.
  expect_error(base + "planner: {wind_ned_mps: [0, 4, 0]}\n",
               "unknown key 'wind_ned_mps' in planner");
}

TEST(Scenario, WaypointMissionLoads) {
  const auto r = load_scenario_file(scenario_path(scenario_dir(), "mission10"));
  ASSERT_TRUE(r.ok) << r.error;
  const Scenario& s = r.scenario;
  EXPECT_EQ(s.path.type, PathType::kWaypoints);
  ASSERT_EQ(s.path.waypoints.size(), 10u);
  // The sharp turns carry their own speed and corridor; the others take the defaults.
  EXPECT_DOUBLE_EQ(*s.path.waypoints[3].speed_mps, 8.0);
  EXPECT_DOUBLE_EQ(*s.path.waypoints[6].corridor_half_width_m, 5.0);
  EXPECT_FALSE(s.path.waypoints[0].speed_mps.has_value());
  EXPECT_TRUE(s.path.waypoints[9].position_ned_m.isApprox(Eigen::Vector3d(100, 170, -40)));
  // 30 m of climb from the start to the last point.
  EXPECT_DOUBLE_EQ(s.start_ned_m.z() - s.path.waypoints.back().position_ned_m.z(), 30.0);
  EXPECT_GT(s.path.waypoints[0].source_line, 0);
  // make_problem is for shapes; a route says where to go instead.
  const auto p = make_problem(s);
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.error.find("make_route"), std::string::npos);
}

TEST(Scenario, WaypointsInLatLonAltAboutHome) {
  // 0.001 deg of latitude is 111.19 m on the 6371 km sphere; 0.001 deg of longitude at 47 deg
  // is 75.83 m; 420 m altitude is 20 m above the 400 m home.
  const auto r = parse_scenario_yaml(R"(
name: ll
start_ned_m: [0, 0, -10]
path:
  type: waypoints
  home: {lat_deg: 47.0, lon_deg: 8.0, alt_m: 400}
  waypoints:
    - {lat_deg: 47.001, lon_deg: 8.0, alt_m: 420, hold_s: 4}
    - {lat_deg: 47.0, lon_deg: 8.001, alt_m: 410}
)");
  ASSERT_TRUE(r.ok) << r.error;
  const auto& w = r.scenario.path.waypoints;
  EXPECT_NEAR(w[0].position_ned_m.x(), 111.19, 0.01);
  EXPECT_NEAR(w[0].position_ned_m.y(), 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(w[0].position_ned_m.z(), -20.0);
  EXPECT_DOUBLE_EQ(w[0].hold_s, 4.0);
  EXPECT_NEAR(w[1].position_ned_m.y(), 75.83, 0.01);
  EXPECT_DOUBLE_EQ(w[1].position_ned_m.z(), -10.0);
}

TEST(Scenario, RejectsBadWaypointFilesWithTheLine) {
  const std::string head =
      "name: t\nstart_ned_m: [0, 0, -10]\npath:\n  type: waypoints\n  waypoints:\n";
  // Line 6 is the first waypoint, line 7 the second.
  expect_error(head + "    - ned_m: [10, 0, -10]\n    - ned_m: [20, 0, -10]\n      spede_mps: 3\n",
               "unknown key 'spede_mps' in path.waypoints[1] (line 7)");
  expect_error(head + "    - ned_m: [10, 0]\n",
               "path.waypoints[0] (line 6).ned_m must be a list of 3");
  expect_error(head + "    - {ned_m: [10, 0, -10], speed_mps: -2}\n",
               "path.waypoints[0] (line 6).speed_mps must be in (0, 40]");
  expect_error(head + "    - {ned_m: [10, 0, -10], hold_s: -1}\n", "hold_s must be in [0, 3600]");
  expect_error(head + "    - {ned_m: [10, 0, -10], corridor_half_width_m: 0}\n",
               "corridor_half_width_m must be in (0, 100]");
  expect_error(head + "    - {lat_deg: 47, lon_deg: 8, alt_m: 400}\n", "path.home is missing");
  expect_error(head + "    - {ned_m: [1, 2, -3], lat_deg: 47}\n", "has both ned_m and");
  expect_error(head + "    - {speed_mps: 3}\n", "needs ned_m or lat_deg/lon_deg/alt_m");
  expect_error(head + "    - {ned_m: [.nan, 0, -10]}\n", "must be finite");
  expect_error(head, "path.waypoints must be a non-empty list");
  expect_error("name: t\nstart_ned_m: [0, 0, -10]\npath:\n  type: line\n  waypoints: []\n",
               "need path.type waypoints");
  expect_error(head + "    - ned_m: [10, 0, -10]\ngeofence: {min_height_m: 50, max_height_m: 20}\n",
               "geofence.min_height_m must be below");
  expect_error(head + "    - ned_m: [10, 0, -10]\nplanner: {max_bank_deg: 95}\n",
               "planner.max_bank_deg must be in (0, 90)");
  expect_error(head + "    - ned_m: [10, 0, -10]\nplanner: {time_budget_ms: -1}\n",
               "time_budget_ms must be >= 0");
  std::string many = head;
  for (int i = 1; i <= kMaxWaypoints + 1; ++i)
    many += "    - ned_m: [" + std::to_string(10 * i) + ", 0, -10]\n";
  expect_error(many, "at most 63");
  // From a file, the error names the file, the waypoint and its line.
  const std::string path = ::testing::TempDir() + "/bad_waypoints.yaml";
  std::ofstream(path) << head << "    - ned_m: [10, 0, -10]\n    - ned_m: [20, 0, -10]\n"
                      << "      hold_s: forever\n";
  const auto r = load_scenario_file(path);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error.rfind(path + ": ", 0), 0u) << r.error;
  EXPECT_NE(r.error.find("path.waypoints[1] (line 7).hold_s must be a number"), std::string::npos)
      << r.error;
}
