// SPDX-License-Identifier: BSD-3-Clause
#include "planner/replan.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace apflight::planner {

namespace {

constexpr double kPolylineSpacing_m = 0.1;
constexpr double kMinTurnSpeed_mps = 0.5;  // slower: leave towards the goal, not along v
constexpr double kProfileStep_s = 0.01;

// Distance along the route against time for a vehicle leaving at v0 (clamped to the cruise
// speed's reach), accelerating or decelerating to the cruise speed and braking to rest at the
// end. Samples every kProfileStep_s; distance.back() == length_m.
std::vector<double> distance_profile(double length_m, double v0_mps, const RouteOptions& o) {
  std::vector<double> d{0.0};
  double v = v0_mps;
  double s = 0.0;
  while (length_m - s > 1e-6 && d.size() < 1000000) {
    const double v_brake = std::sqrt(2.0 * o.decel_mps2 * (length_m - s));
    v = v < o.speed_mps ? std::min(o.speed_mps, v + o.accel_mps2 * kProfileStep_s)
                        : std::max(o.speed_mps, v - o.decel_mps2 * kProfileStep_s);
    v = std::max(0.05, std::min(v, v_brake));
    s = std::min(length_m, s + v * kProfileStep_s);
    d.push_back(s);
  }
  return d;
}

// Unit direction in which a path polyline leaves its first point (over its first 2 m).
Eigen::Vector3d departure_dir(const std::vector<Eigen::Vector3d>& pts) {
  for (const Eigen::Vector3d& q : pts) {
    if ((q - pts.front()).norm() >= 2.0) return (q - pts.front()).normalized();
  }
  return Eigen::Vector3d::Zero();
}

double polyline_length_m(const std::vector<Eigen::Vector3d>& pts) {
  double length_m = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) length_m += (pts[i] - pts[i - 1]).norm();
  return length_m;
}

}  // namespace

StartState state_at(const trajectory::PolyTrajectory& t, double t_s) {
  const trajectory::TrajectorySample s = t.sample(t_s);
  StartState st;
  st.position_m = s.position_m;
  st.velocity_mps = s.velocity_mps;
  st.acceleration_mps2 = s.acceleration_mps2;
  st.jerk_mps3 = s.jerk_mps3;
  return st;
}

RouteOptions route_options(const Scenario& s) {
  RouteOptions o;
  // The fractions make_problem uses for its rest-to-rest profile.
  o.speed_mps = 0.97 * s.planner.v_max_mps;
  o.accel_mps2 = 0.85 * s.planner.a_max_mps2;
  o.decel_mps2 = 0.85 * s.planner.a_min_mps2;
  o.piece_duration_s = s.piece_duration_s;
  o.corridor_half_size_m = s.corridor_half_size_m;
  o.flight_volume = s.flight_volume;
  return o;
}

std::vector<Eigen::Vector3d> transfer_polyline(const StartState& start, const Eigen::Vector3d& to,
                                               const Eigen::Vector3d& arrive_dir) {
  const Eigen::Vector3d from = start.position_m;
  const double dist = (to - from).norm();
  if (dist < kPolylineSpacing_m) return {from};
  const Eigen::Vector3d chord = (to - from) / dist;
  const double speed = start.velocity_mps.norm();
  const Eigen::Vector3d d0 = speed > kMinTurnSpeed_mps ? start.velocity_mps / speed : chord;
  const Eigen::Vector3d d1 = arrive_dir.norm() > 0.5 ? arrive_dir.normalized() : chord;
  // Hermite tangents of the chord's length: the curve is at most about twice the chord long.
  const int n = static_cast<int>(std::ceil(2.5 * dist / kPolylineSpacing_m));
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(static_cast<size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double u = static_cast<double>(k) / n, u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
    const double h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    pts.push_back(h00 * from + h10 * dist * d0 + h01 * to + h11 * dist * d1);
  }
  return pts;
}

ProblemBuildResult make_problem_along(const std::vector<Eigen::Vector3d>& route,
                                      const StartState& start, const RouteOptions& o) {
  ProblemBuildResult r;
  PlanProblem& p = r.problem;
  if (route.empty()) {
    r.error = "empty route";
    return r;
  }
  p.start_ned_m = start.position_m;
  p.start_velocity_mps = start.velocity_mps;
  p.start_acceleration_mps2 = start.acceleration_mps2;
  p.start_jerk_mps3 = start.jerk_mps3;
  p.end_ned_m = route.back();
  std::vector<double> arc(route.size(), 0.0);
  for (size_t i = 1; i < route.size(); ++i) arc[i] = arc[i - 1] + (route[i] - route[i - 1]).norm();
  if (!(arc.back() <= kMaxPathLength_m)) {
    r.error = "route longer than " + std::to_string(static_cast<int>(kMaxPathLength_m)) + " m";
    return r;
  }
  const std::vector<double> d = distance_profile(arc.back(), start.velocity_mps.norm(), o);
  const double total_s = kProfileStep_s * static_cast<double>(d.size() - 1);
  // At least two pieces: a moving start needs room to turn and stop even on a short route.
  const int m = std::clamp(static_cast<int>(std::lround(total_s / o.piece_duration_s)), 2,
                           std::max(2, o.max_pieces));
  const double dt = std::max(total_s, 0.2) / m;
  for (int k = 1; k < m; ++k) {
    const size_t idx =
        std::min(d.size() - 1, static_cast<size_t>(std::lround(k * dt / kProfileStep_s)));
    const Eigen::Vector3d q = polyline_point_at(route, arc, d[idx]);
    const Eigen::Vector3d half =
        d[idx] < o.transfer_length_m ? o.transfer_corridor_half_size_m : o.corridor_half_size_m;
    if (!append_box_waypoint(q, half, o.flight_volume, &p)) {
      r.error = "the flight volume excludes waypoint " + std::to_string(k) + " of the route";
      return r;
    }
  }
  p.initial_durations_s.assign(static_cast<size_t>(m), dt);
  if (o.flight_volume && !contains(*o.flight_volume, p.end_ned_m, 1e-9)) {
    r.error = "the flight volume excludes the end point of the route";
    return r;
  }
  r.ok = true;
  return r;
}

ProblemBuildResult make_problem_from_state(const Scenario& s, const StartState& start,
                                           int max_pieces) {
  const std::vector<Eigen::Vector3d> path = path_polyline(s);
  std::vector<Eigen::Vector3d> route = transfer_polyline(start, path.front(), departure_dir(path));
  RouteOptions o = route_options(s);
  o.max_pieces = max_pieces;
  o.transfer_length_m = polyline_length_m(route);
  route.insert(route.end(), path.begin() + 1, path.end());
  return make_problem_along(route, start, o);
}

ProblemBuildResult make_goto_problem(const Eigen::Vector3d& target_ned_m, const StartState& start,
                                     const RouteOptions& o) {
  if (!target_ned_m.allFinite()) {
    ProblemBuildResult r;
    r.error = "goto target is not finite";
    return r;
  }
  const std::vector<Eigen::Vector3d> route =
      transfer_polyline(start, target_ned_m, Eigen::Vector3d::Zero());
  RouteOptions with_transfer = o;
  with_transfer.transfer_length_m = polyline_length_m(route);
  return make_problem_along(route, start, with_transfer);
}

}  // namespace apflight::planner
