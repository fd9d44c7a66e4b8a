// SPDX-License-Identifier: BSD-3-Clause
#include "planner/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "geo/local_projection.hpp"
#include "planner/speed_profile.hpp"

namespace apflight::planner {

const char* to_string(PathType t) {
  switch (t) {
    case PathType::kCircle: return "circle";
    case PathType::kFigure8: return "figure8";
    case PathType::kLine: return "line";
    case PathType::kHover: return "hover";
    case PathType::kWaypoints: return "waypoints";
  }
  return "unknown";
}

namespace {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void check_keys(const YAML::Node& n, const std::set<std::string>& allowed,
                const std::string& where) {
  if (!n.IsMap()) throw ScenarioError(where + " must be a mapping");
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) throw ScenarioError("unknown key '" + key + "' in " + where);
  }
}

double read_double(const YAML::Node& n, const std::string& where) {
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw ScenarioError(where + " must be a number");
  }
  if (!std::isfinite(v)) throw ScenarioError(where + " must be finite (got NaN or inf)");
  return v;
}

void maybe(const YAML::Node& parent, const char* key, const std::string& where, double* out) {
  if (parent[key]) *out = read_double(parent[key], where + "." + key);
}

Eigen::Vector3d read_vec3(const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence() || n.size() != 3) throw ScenarioError(where + " must be a list of 3 numbers");
  return {read_double(n[0], where + "[0]"), read_double(n[1], where + "[1]"),
          read_double(n[2], where + "[2]")};
}

std::string format_g(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// Wind forecast: finite (read_vec3) and at most kMaxWindSpeed_mps in magnitude.
Eigen::Vector3d read_wind(const YAML::Node& n) {
  const Eigen::Vector3d w = read_vec3(n, "wind_ned_mps");
  if (!(w.norm() <= kMaxWindSpeed_mps)) {
    throw ScenarioError("wind_ned_mps magnitude " + format_g(w.norm()) + " m/s exceeds " +
                        format_g(kMaxWindSpeed_mps) + " m/s");
  }
  return w;
}

void require_positive(double v, const std::string& what) {
  if (!(v > 0.0)) throw ScenarioError(what + " must be positive (got " + std::to_string(v) + ")");
}

void read_planner(const YAML::Node& n, Scenario* s) {
  check_keys(n,
             {"a_max_mps2", "a_min_mps2", "omega_max_radps", "time_weight", "samples_per_piece",
              "piece_duration_s", "weight_speed", "weight_tangential_acc", "weight_omega",
              "penalty_smoothing", "constraint_margin", "corridor_norm_weight", "phi", "lbfgs",
              "time_budget_ms", "max_flight_path_angle_deg", "max_bank_deg"},
             "planner");
  PlannerConfig& c = s->planner;
  maybe(n, "a_max_mps2", "planner", &c.a_max_mps2);
  maybe(n, "a_min_mps2", "planner", &c.a_min_mps2);
  if (n["omega_max_radps"])
    c.omega_max_radps = read_vec3(n["omega_max_radps"], "planner.omega_max_radps");
  maybe(n, "time_weight", "planner", &c.time_weight);
  if (n["samples_per_piece"]) {
    const double k = read_double(n["samples_per_piece"], "planner.samples_per_piece");
    if (k != std::floor(k) || k < 2 || k > 1000) {
      throw ScenarioError("planner.samples_per_piece must be an integer in 2..1000");
    }
    c.samples_per_piece = static_cast<int>(k);
  }
  maybe(n, "piece_duration_s", "planner", &s->piece_duration_s);
  maybe(n, "weight_speed", "planner", &c.weight_speed);
  maybe(n, "weight_tangential_acc", "planner", &c.weight_tangential_acc);
  maybe(n, "weight_omega", "planner", &c.weight_omega);
  maybe(n, "penalty_smoothing", "planner", &c.penalty_smoothing);
  maybe(n, "constraint_margin", "planner", &c.constraint_margin);
  maybe(n, "corridor_norm_weight", "planner", &c.corridor_norm_weight);
  maybe(n, "time_budget_ms", "planner", &c.time_budget_ms);
  RouteLimits& rl = s->route_limits;
  maybe(n, "max_flight_path_angle_deg", "planner", &rl.max_flight_path_angle_deg);
  maybe(n, "max_bank_deg", "planner", &rl.max_bank_deg);
  if (!(rl.max_flight_path_angle_deg > 0.0 && rl.max_flight_path_angle_deg < 90.0))
    throw ScenarioError("planner.max_flight_path_angle_deg must be in (0, 90)");
  if (!(rl.max_bank_deg > 0.0 && rl.max_bank_deg < 90.0))
    throw ScenarioError("planner.max_bank_deg must be in (0, 90)");
  if (n["phi"]) {
    const YAML::Node p = n["phi"];
    check_keys(p, {"phi11", "phi13", "phi31", "phi33"}, "planner.phi");
    maybe(p, "phi11", "planner.phi", &c.flatness.phi.phi11);
    maybe(p, "phi13", "planner.phi", &c.flatness.phi.phi13);
    maybe(p, "phi31", "planner.phi", &c.flatness.phi.phi31);
    maybe(p, "phi33", "planner.phi", &c.flatness.phi.phi33);
  }
  if (n["lbfgs"]) {
    const YAML::Node l = n["lbfgs"];
    check_keys(l, {"mem_size", "g_epsilon", "past", "delta", "max_iterations"}, "planner.lbfgs");
    auto read_int = [&](const char* key, int* out, int lo, int hi) {
      if (!l[key]) return;
      const double v = read_double(l[key], std::string("planner.lbfgs.") + key);
      if (v != std::floor(v) || v < lo || v > hi) {
        throw ScenarioError(std::string("planner.lbfgs.") + key + " must be an integer in " +
                            std::to_string(lo) + ".." + std::to_string(hi));
      }
      *out = static_cast<int>(v);
    };
    read_int("mem_size", &c.lbfgs.mem_size, 1, 64);
    read_int("past", &c.lbfgs.past, 0, 100);
    read_int("max_iterations", &c.lbfgs.max_iterations, 1, 100000);
    maybe(l, "g_epsilon", "planner.lbfgs", &c.lbfgs.g_epsilon);
    maybe(l, "delta", "planner.lbfgs", &c.lbfgs.delta);
    if (c.lbfgs.g_epsilon < 0.0 || c.lbfgs.delta < 0.0) {
      throw ScenarioError("planner.lbfgs tolerances must be >= 0");
    }
  }
}

// "path.waypoints[3] (line 14)": names a waypoint field the way an editor finds it.
std::string waypoint_where(const YAML::Node& n, size_t i) {
  return "path.waypoints[" + std::to_string(i) + "] (line " + std::to_string(n.Mark().line + 1) +
         ")";
}

// Largest corridor half-width a waypoint may ask for (more is taken for a typo).
constexpr double kMaxCorridorHalfWidth_m = 100.0;

WaypointSpec read_waypoint(const YAML::Node& n, size_t i, const geo::LocalProjection* home,
                           double home_alt_m) {
  const std::string where = waypoint_where(n, i);
  check_keys(
      n, {"ned_m", "lat_deg", "lon_deg", "alt_m", "speed_mps", "corridor_half_width_m", "hold_s"},
      where);
  WaypointSpec w;
  w.source_line = n.Mark().line + 1;
  const bool global = n["lat_deg"] || n["lon_deg"] || n["alt_m"];
  if (n["ned_m"] && global)
    throw ScenarioError(where + " has both ned_m and lat_deg/lon_deg/alt_m");
  if (n["ned_m"]) {
    w.position_ned_m = read_vec3(n["ned_m"], where + ".ned_m");
  } else if (global) {
    if (!home) throw ScenarioError(where + " uses lat_deg/lon_deg/alt_m but path.home is missing");
    if (!n["lat_deg"] || !n["lon_deg"] || !n["alt_m"])
      throw ScenarioError(where + " needs all of lat_deg, lon_deg and alt_m");
    geo::LatLonDeg ll{read_double(n["lat_deg"], where + ".lat_deg"),
                      read_double(n["lon_deg"], where + ".lon_deg")};
    if (std::abs(ll.lat_deg) > 90.0 || std::abs(ll.lon_deg) > 180.0)
      throw ScenarioError(where + " latitude/longitude out of range");
    double north_m = 0.0, east_m = 0.0;
    home->to_local(ll, &north_m, &east_m);
    w.position_ned_m = {north_m, east_m, -(read_double(n["alt_m"], where + ".alt_m") - home_alt_m)};
  } else {
    throw ScenarioError(where + " needs ned_m or lat_deg/lon_deg/alt_m");
  }
  if (n["speed_mps"]) {
    w.speed_mps = read_double(n["speed_mps"], where + ".speed_mps");
    if (!(*w.speed_mps > 0.0 && *w.speed_mps <= 40.0))
      throw ScenarioError(where + ".speed_mps must be in (0, 40]");
  }
  if (n["corridor_half_width_m"]) {
    w.corridor_half_width_m =
        read_double(n["corridor_half_width_m"], where + ".corridor_half_width_m");
    if (!(*w.corridor_half_width_m > 0.0 && *w.corridor_half_width_m <= kMaxCorridorHalfWidth_m))
      throw ScenarioError(where + ".corridor_half_width_m must be in (0, " +
                          format_g(kMaxCorridorHalfWidth_m) + "]");
  }
  if (n["hold_s"]) {
    w.hold_s = read_double(n["hold_s"], where + ".hold_s");
    if (!(w.hold_s >= 0.0 && w.hold_s <= trajectory::kMaxPieceDuration_s))
      throw ScenarioError(where + ".hold_s must be in [0, 3600]");
  }
  return w;
}

std::vector<WaypointSpec> read_waypoints(const YAML::Node& p) {
  std::optional<geo::LocalProjection> home;
  double home_alt_m = 0.0;
  if (p["home"]) {
    const YAML::Node h = p["home"];
    check_keys(h, {"lat_deg", "lon_deg", "alt_m"}, "path.home");
    if (!h["lat_deg"] || !h["lon_deg"] || !h["alt_m"])
      throw ScenarioError("path.home needs lat_deg, lon_deg and alt_m");
    home.emplace(read_double(h["lat_deg"], "path.home.lat_deg"),
                 read_double(h["lon_deg"], "path.home.lon_deg"));
    if (!home->valid()) throw ScenarioError("path.home latitude/longitude out of range");
    home_alt_m = read_double(h["alt_m"], "path.home.alt_m");
  }
  const YAML::Node list = p["waypoints"];
  if (!list || !list.IsSequence() || list.size() == 0)
    throw ScenarioError("path.waypoints must be a non-empty list (path.type waypoints)");
  if (list.size() > static_cast<size_t>(kMaxWaypoints))
    throw ScenarioError("path.waypoints lists " + std::to_string(list.size()) +
                        " points; at most " + std::to_string(kMaxWaypoints));
  std::vector<WaypointSpec> out;
  for (size_t i = 0; i < list.size(); ++i)
    out.push_back(read_waypoint(list[i], i, home ? &*home : nullptr, home_alt_m));
  return out;
}

Geofence read_geofence(const YAML::Node& n) {
  check_keys(n, {"max_distance_m", "min_height_m", "max_height_m"}, "geofence");
  Geofence g;
  maybe(n, "max_distance_m", "geofence", &g.max_distance_m);
  maybe(n, "min_height_m", "geofence", &g.min_height_m);
  maybe(n, "max_height_m", "geofence", &g.max_height_m);
  require_positive(g.max_distance_m, "geofence.max_distance_m");
  if (!(g.min_height_m < g.max_height_m))
    throw ScenarioError("geofence.min_height_m must be below geofence.max_height_m");
  return g;
}

Scenario parse(const YAML::Node& root, const ScenarioOverrides& ov) {
  Scenario s;
  check_keys(root,
             {"name", "description", "start_ned_m", "speed_mps", "wind_ned_mps", "path", "corridor",
              "geofence", "planner"},
             "scenario");
  if (!root["name"]) throw ScenarioError("missing 'name'");
  s.name = root["name"].as<std::string>();
  if (root["description"]) s.description = root["description"].as<std::string>();
  if (!root["start_ned_m"]) throw ScenarioError("missing 'start_ned_m' (the hover start point)");
  s.start_ned_m = read_vec3(root["start_ned_m"], "start_ned_m");
  if (!root["path"]) throw ScenarioError("missing 'path'");
  const YAML::Node p = root["path"];
  check_keys(p,
             {"type", "radius_m", "laps", "length_m", "heading_deg", "turn", "hover_s", "home",
              "waypoints"},
             "path");
  if (!p["type"]) throw ScenarioError("missing 'path.type'");
  const std::string type = p["type"].as<std::string>();
  if (type == "circle")
    s.path.type = PathType::kCircle;
  else if (type == "figure8")
    s.path.type = PathType::kFigure8;
  else if (type == "line")
    s.path.type = PathType::kLine;
  else if (type == "hover")
    s.path.type = PathType::kHover;
  else if (type == "waypoints")
    s.path.type = PathType::kWaypoints;
  else
    throw ScenarioError("path.type must be circle, figure8, line, hover or waypoints (got '" +
                        type + "')");
  if (s.path.type == PathType::kWaypoints)
    s.path.waypoints = read_waypoints(p);
  else if (p["waypoints"] || p["home"])
    throw ScenarioError("path.waypoints and path.home need path.type waypoints");
  maybe(p, "radius_m", "path", &s.path.radius_m);
  maybe(p, "laps", "path", &s.path.laps);
  maybe(p, "length_m", "path", &s.path.length_m);
  maybe(p, "heading_deg", "path", &s.path.heading_deg);
  maybe(p, "hover_s", "path", &s.path.hover_s);
  if (p["turn"]) {
    const std::string turn = p["turn"].as<std::string>();
    if (turn != "right" && turn != "left") throw ScenarioError("path.turn must be right or left");
    s.path.turn_right = turn == "right";
  }
  if (root["speed_mps"]) s.speed_mps = read_double(root["speed_mps"], "speed_mps");
  if (root["wind_ned_mps"]) s.planner.wind_ned_mps = read_wind(root["wind_ned_mps"]);
  if (root["corridor"]) {
    const YAML::Node c = root["corridor"];
    check_keys(c, {"box_half_size_m", "flight_volume"}, "corridor");
    if (c["box_half_size_m"])
      s.corridor_half_size_m = read_vec3(c["box_half_size_m"], "corridor.box_half_size_m");
    if (c["flight_volume"]) {
      const YAML::Node fv = c["flight_volume"];
      check_keys(fv, {"A", "b"}, "corridor.flight_volume");
      if (!fv["A"] || !fv["b"] || !fv["A"].IsSequence() || !fv["b"].IsSequence() ||
          fv["A"].size() != fv["b"].size() || fv["A"].size() == 0) {
        throw ScenarioError(
            "corridor.flight_volume needs lists A (rows of 3) and b of equal length");
      }
      HPolytope h;
      const auto rows = static_cast<Eigen::Index>(fv["A"].size());
      h.a.resize(rows, 3);
      h.b.resize(rows);
      for (Eigen::Index i = 0; i < rows; ++i) {
        const std::string w = "corridor.flight_volume.A[" + std::to_string(i) + "]";
        h.a.row(i) = read_vec3(fv["A"][static_cast<size_t>(i)], w).transpose();
        if (!(h.a.row(i).norm() > 0.0)) throw ScenarioError(w + " is a zero normal");
        h.b(i) = read_double(fv["b"][static_cast<size_t>(i)], "corridor.flight_volume.b");
      }
      s.flight_volume = h;
    }
  }
  if (root["geofence"]) s.geofence = read_geofence(root["geofence"]);
  if (root["planner"]) read_planner(root["planner"], &s);
  if (ov.speed_mps) s.speed_mps = *ov.speed_mps;
  if (ov.radius_m) s.path.radius_m = *ov.radius_m;

  // Validation.
  if (!std::isfinite(s.speed_mps)) throw ScenarioError("speed must be finite");
  require_positive(s.speed_mps, "speed_mps");
  if (s.speed_mps > 40.0)
    throw ScenarioError("speed_mps above 40 m/s is outside the flight envelope");
  if (!std::isfinite(s.path.radius_m)) throw ScenarioError("radius must be finite");
  require_positive(s.path.radius_m, "path.radius_m");
  require_positive(s.path.laps, "path.laps");
  require_positive(s.path.length_m, "path.length_m");
  require_positive(s.path.hover_s, "path.hover_s");
  // The path is sampled every 0.1 m; bound it before sampling so a typo cannot ask for 10^12
  // points (or overflow the point count).
  double length_m = path_length_m(s.path);
  if (s.path.type == PathType::kWaypoints)
    length_m += (s.path.waypoints.front().position_ned_m - s.start_ned_m).norm();
  if (s.path.type != PathType::kHover && !(length_m <= kMaxPathLength_m)) {
    throw ScenarioError("path is " + std::to_string(length_m) + " m long; at most " +
                        std::to_string(kMaxPathLength_m) + " m");
  }
  if (s.path.hover_s > trajectory::kMaxPieceDuration_s)
    throw ScenarioError("path.hover_s above 3600 s");
  for (int i = 0; i < 3; ++i)
    require_positive(s.corridor_half_size_m(i), "corridor.box_half_size_m");
  require_positive(s.piece_duration_s, "planner.piece_duration_s");
  if (s.flight_volume && !contains(*s.flight_volume, s.start_ned_m, 1e-9)) {
    throw ScenarioError("corridor.flight_volume excludes the start point");
  }
  s.planner.v_max_mps = s.speed_mps;
  if (const std::string e = validate(s.planner); !e.empty()) throw ScenarioError("planner: " + e);
  return s;
}

ScenarioLoadResult fail(const std::string& msg) {
  ScenarioLoadResult r;
  r.error = msg;
  return r;
}

}  // namespace

ScenarioLoadResult parse_scenario_yaml(const std::string& text, const ScenarioOverrides& ov) {
  try {
    const YAML::Node root = YAML::Load(text);
    ScenarioLoadResult r;
    r.scenario = parse(root, ov);
    r.ok = true;
    return r;
  } catch (const ScenarioError& e) {
    return fail(std::string("scenario: ") + e.what());
  } catch (const YAML::Exception& e) {
    return fail(std::string("scenario: YAML error: ") + e.what());
  } catch (const std::exception& e) {
    return fail(std::string("scenario: ") + e.what());
  }
}

ScenarioLoadResult load_scenario_file(const std::string& path, const ScenarioOverrides& ov) {
  std::ifstream f(path);
  if (!f) return fail("scenario: cannot open '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  ScenarioLoadResult r = parse_scenario_yaml(ss.str(), ov);
  if (!r.ok) r.error = path + ": " + r.error;
  return r;
}

std::string scenario_path(const std::string& dir, const std::string& name) {
  const bool is_path = name.find('/') != std::string::npos ||
                       (name.size() > 5 && name.compare(name.size() - 5, 5, ".yaml") == 0);
  return is_path ? name : dir + "/" + name + ".yaml";
}

namespace {
// Whole laps (the figure-8 is flown as whole laps); capped before rounding so it stays an int.
int figure8_laps(const PathSpec& p) {
  return std::max(1, static_cast<int>(std::lround(std::min(p.laps, 1000.0))));
}
}  // namespace

double path_length_m(const PathSpec& p) {
  switch (p.type) {
    case PathType::kHover: return 0.0;
    case PathType::kLine: return p.length_m;
    case PathType::kCircle: return 2.0 * M_PI * p.radius_m * p.laps;
    case PathType::kFigure8: return 4.0 * M_PI * p.radius_m * figure8_laps(p);
    case PathType::kWaypoints: {
      // From the first point on; the leg from the start point is not part of PathSpec.
      double length_m = 0.0;
      for (size_t i = 1; i < p.waypoints.size(); ++i)
        length_m += (p.waypoints[i].position_ned_m - p.waypoints[i - 1].position_ned_m).norm();
      return length_m;
    }
  }
  return 0.0;
}

std::vector<Eigen::Vector3d> path_polyline(const Scenario& s) {
  const double psi = s.path.heading_deg * M_PI / 180.0;
  const Eigen::Vector3d h(std::cos(psi), std::sin(psi), 0.0);
  const Eigen::Vector3d right(-std::sin(psi), std::cos(psi), 0.0);
  const double side = s.path.turn_right ? 1.0 : -1.0;
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d p0 = s.start_ned_m;
  switch (s.path.type) {
    case PathType::kHover: pts.push_back(p0); break;
    case PathType::kLine: {
      const int n = static_cast<int>(std::ceil(s.path.length_m / 0.1));
      for (int k = 0; k <= n; ++k) pts.push_back(p0 + h * (s.path.length_m * k / n));
      break;
    }
    case PathType::kCircle: {
      const double r = s.path.radius_m, span = 2.0 * M_PI * s.path.laps;
      const Eigen::Vector3d c = p0 + side * r * right;
      const int n = static_cast<int>(std::ceil(span * r / 0.1));
      for (int k = 0; k <= n; ++k) {
        const double th = span * k / n;
        pts.push_back(c + r * (-side * right * std::cos(th) + h * std::sin(th)));
      }
      break;
    }
    case PathType::kFigure8: {
      // Two tangent circles through the start point: first a full turn to `side`, then a full
      // turn to the other side, both leaving the crossing along h (bank reversal at the crossing).
      const double r = s.path.radius_m;
      const int laps = figure8_laps(s.path);
      const int n = static_cast<int>(std::ceil(2.0 * M_PI * r / 0.1));
      pts.push_back(p0);
      for (int lap = 0; lap < laps; ++lap) {
        for (const double sd : {side, -side}) {
          const Eigen::Vector3d c = p0 + sd * r * right;
          for (int k = 1; k <= n; ++k) {
            const double th = 2.0 * M_PI * k / n;
            pts.push_back(c + r * (-sd * right * std::cos(th) + h * std::sin(th)));
          }
        }
      }
      break;
    }
    case PathType::kWaypoints: {
      Eigen::Vector3d prev = p0;
      pts.push_back(p0);
      for (const WaypointSpec& w : s.path.waypoints) {
        const Eigen::Vector3d leg = w.position_ned_m - prev;
        const int n = std::max(1, static_cast<int>(std::ceil(leg.norm() / 0.1)));
        for (int k = 1; k <= n; ++k) pts.push_back(prev + leg * (static_cast<double>(k) / n));
        prev = w.position_ned_m;
      }
      break;
    }
  }
  return pts;
}

ProblemBuildResult make_problem(const Scenario& s) {
  ProblemBuildResult r;
  if (s.path.type == PathType::kWaypoints) {
    r.error = "waypoint routes are built by make_route (planner/route.hpp)";
    return r;
  }
  const std::vector<Eigen::Vector3d> pts = path_polyline(s);
  PlanProblem& p = r.problem;
  p.start_ned_m = pts.front();
  p.end_ned_m = pts.back();
  p.hover_duration_s = s.path.hover_s;
  if (pts.size() == 1) {
    r.ok = true;
    return r;
  }
  std::vector<double> arc(pts.size(), 0.0);
  double length_m = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) {
    length_m += (pts[i] - pts[i - 1]).norm();
    arc[i] = length_m;
  }
  const TrapezoidProfile prof = initial_guess_profile(length_m, s.planner);
  const int m = std::clamp(static_cast<int>(std::lround(prof.total_s() / s.piece_duration_s)), 2,
                           trajectory::kMaxPieces);
  const double dt = prof.total_s() / m;
  for (int k = 1; k < m; ++k) {
    const Eigen::Vector3d q = polyline_point_at(pts, arc, prof.distance_at(k * dt));
    if (!append_box_waypoint(q, s.corridor_half_size_m, s.flight_volume, &p)) {
      r.error = "corridor.flight_volume excludes waypoint " + std::to_string(k) + " of the path";
      return r;
    }
  }
  p.initial_durations_s.assign(static_cast<size_t>(m), dt);
  if (s.flight_volume && !contains(*s.flight_volume, p.end_ned_m, 1e-9)) {
    r.error = "corridor.flight_volume excludes the end point of the path";
    return r;
  }
  r.ok = true;
  return r;
}

}  // namespace apflight::planner
