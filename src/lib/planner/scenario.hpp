// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Flight scenarios (sitl/scenarios/<name>.yaml), shared by apflight-plan and the SITL: where
// the vehicle takes off to and hovers, the path it flies (every scenario starts and ends in
// hover at rest), the waypoint corridors and the planner parameters. Set-up code.
//
// Keys (unknown keys are rejected; all lengths in metres, NED):
//   name: circle                      description: "..."
//   start_ned_m: [0, 0, -10]          hover start point, also the end of closed paths
//   speed_mps: 10                     cruise speed = planner V_max (--speed overrides); a
//                                     bound on the ground speed, also in wind
//   wind_ned_mps: [0, 4, 0]           optional constant wind forecast (velocity of the air,
//                                     NED, m/s; default [0, 0, 0]): the planner's a_t and
//                                     body-rate limits (and its alpha metric) hold in the air
//                                     frame (PlannerConfig::wind_ned_mps); finite, magnitude
//                                     <= 30 m/s (kMaxWindSpeed_mps)
//   path:
//     type: circle | figure8 | line | hover | waypoints
//     radius_m: 25       circle radius; figure8: radius of its two tangent circles (--radius)
//     laps: 1            circle repetitions (any > 0); figure8: whole figures (rounded, >= 1)
//     length_m: 150      line length
//     heading_deg: 0     initial direction of travel, clockwise from north
//     turn: right        circle / figure8 first turn: right | left
//     hover_s: 10        hover: duration
//     home: {lat_deg: 47.4, lon_deg: 8.5, alt_m: 400}   waypoints given in lat/lon/alt: the
//                        NED origin (the take-off point)
//     waypoints:         the route after start_ned_m, flown in order, ending in hover at the
//                        last point (docs/missions.md); each entry is a mapping:
//       - ned_m: [60, 0, -15]              or  lat_deg: .., lon_deg: .., alt_m: .. (needs home)
//         speed_mps: 6                     speed limit through the point (default speed_mps)
//         corridor_half_width_m: 4         horizontal half-width of the corridor around the
//                                          point and the leg to it (default box_half_size_m[0])
//         hold_s: 5                        hover here for this long (backward transition,
//                                          hover, forward transition)
//   geofence: {max_distance_m: 1000, min_height_m: 2, max_height_m: 120}   (see Geofence)
//   corridor:
//     box_half_size_m: [2, 2, 0.5]   axis-aligned box around each initial waypoint
//     flight_volume: {A: [[nx, ny, nz], ...], b: [...]}   optional H-polytope A x <= b
//   planner: see PlannerConfig; keys a_max_mps2, a_min_mps2, omega_max_radps, time_weight,
//     samples_per_piece, piece_duration_s, weight_speed, weight_tangential_acc, weight_omega,
//     penalty_smoothing, constraint_margin, corridor_norm_weight, phi: {phi11, phi13, phi31,
//     phi33}, lbfgs: {mem_size, g_epsilon, past, delta, max_iterations}, time_budget_ms;
//     route limits (RouteLimits): max_flight_path_angle_deg, max_bank_deg
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "planner/corridor.hpp"
#include "planner/planner.hpp"

namespace apflight::planner {

enum class PathType { kCircle, kFigure8, kLine, kHover, kWaypoints };
const char* to_string(PathType t);

// One point of a waypoint route (path.waypoints), in local NED about the take-off point.
struct WaypointSpec {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  std::optional<double> speed_mps;              // limit through the point; default the cruise
  std::optional<double> corridor_half_width_m;  // default Scenario::corridor_half_size_m.x()
  double hold_s = 0.0;                          // > 0: hover here for this long
  int source_line = 0;                          // 1-based YAML line, 0 when built in code
};

struct PathSpec {
  PathType type = PathType::kHover;
  double radius_m = 25.0;
  double laps = 1.0;
  double length_m = 150.0;
  double heading_deg = 0.0;
  bool turn_right = true;
  double hover_s = 10.0;
  std::vector<WaypointSpec> waypoints;  // kWaypoints: the route after the start point
};

// Where a route may go, about the NED origin (the take-off point). The defaults are the EU
// open category's 120 m height ceiling, visual line of sight of about 1 km, and 2 m of ground
// clearance below which a tail-sitter in forward flight has no room to recover.
struct Geofence {
  double max_distance_m = 1000.0;  // horizontal distance from the origin
  double min_height_m = 2.0;       // height above the origin (-down)
  double max_height_m = 120.0;
};

// Most waypoints a route may list: a leg takes at least one of the 64 trajectory pieces.
inline constexpr int kMaxWaypoints = 63;

// Longest path a scenario may describe (about 25 min at 13 m/s); longer is a typo.
inline constexpr double kMaxPathLength_m = 20000.0;

// Length of the path as flown (figure-8 laps rounded to whole laps, as path_polyline does;
// waypoints: from the first point, without the leg from the start point).
double path_length_m(const PathSpec& p);

struct Scenario {
  std::string name;
  std::string description;
  Eigen::Vector3d start_ned_m{0.0, 0.0, -10.0};
  double speed_mps = 10.0;
  PathSpec path;
  Eigen::Vector3d corridor_half_size_m{2.0, 2.0, 0.5};
  std::optional<HPolytope> flight_volume;
  Geofence geofence;
  double piece_duration_s = 1.5;  // target piece duration of the initial time allocation
  PlannerConfig planner;          // v_max_mps = speed_mps, wind_ned_mps from the top-level key
  RouteLimits route_limits;       // waypoint routes: climb and turn limits
};

struct ScenarioOverrides {
  std::optional<double> speed_mps;
  std::optional<double> radius_m;
};

struct ScenarioLoadResult {
  bool ok = false;
  std::string error;
  Scenario scenario;
};

// Parses, applies overrides, validates. Never throws.
ScenarioLoadResult parse_scenario_yaml(const std::string& text, const ScenarioOverrides& ov = {});
ScenarioLoadResult load_scenario_file(const std::string& path, const ScenarioOverrides& ov = {});
// name -> dir/name.yaml; a name ending in .yaml (or containing '/') is used as a path.
std::string scenario_path(const std::string& dir, const std::string& name_or_path);

// The path as a dense polyline (spacing <= 0.1 m) from start to end; one point for hover.
std::vector<Eigen::Vector3d> path_polyline(const Scenario& s);

struct ProblemBuildResult {
  bool ok = false;
  std::string error;
  PlanProblem problem;
};
// Shapes only (not kWaypoints: see route.hpp). Initial guess: waypoints where a rest-to-rest
// trapezoidal speed profile puts the vehicle at equal time steps of about piece_duration_s;
// corridor = box around each, cut by the flight volume.
ProblemBuildResult make_problem(const Scenario& s);

}  // namespace apflight::planner
