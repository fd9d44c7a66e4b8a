// SPDX-License-Identifier: BSD-3-Clause
#include "planner/route.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "constants/constants.hpp"
#include "planner/speed_profile.hpp"

namespace apflight::planner {

namespace {

// Lateral acceleration of a coordinated turn at the bank limit, g tan(bank).
double max_lateral_acc_mps2(const RouteLimits& limits) {
  return kGravity_mps2 * std::tan(limits.max_bank_deg * M_PI / 180.0);
}

// x with `digits` decimals; digits < 0: shortest form (%g).
std::string fmt(double x, int digits) {
  char buf[48];
  if (digits < 0)
    std::snprintf(buf, sizeof buf, "%g", x);
  else
    std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

// "waypoint 3 (line 14)": the user's numbering (1-based) and where it is in the file.
std::string name_of(const WaypointSpec& w, size_t index) {
  std::string n = "waypoint " + std::to_string(index + 1);
  if (w.source_line > 0) n += " (line " + std::to_string(w.source_line) + ")";
  return n;
}

RouteBuildResult refuse(Refusal why, std::string msg) {
  RouteBuildResult r;
  r.refusal = why;
  r.error = std::move(msg);
  return r;
}

double half_width_m(const Scenario& s, const WaypointSpec& w) {
  return w.corridor_half_width_m.value_or(s.corridor_half_size_m.x());
}

double speed_through_mps(const Scenario& s, const WaypointSpec& w) {
  return std::min(s.planner.v_max_mps, w.speed_mps.value_or(s.planner.v_max_mps));
}

// Empty string when p is inside the geofence and the flight volume.
std::string bounds_error(const Scenario& s, const Eigen::Vector3d& p) {
  const Geofence& g = s.geofence;
  const double dist_m = p.head<2>().norm(), height_m = -p.z();
  if (dist_m > g.max_distance_m)
    return "is " + fmt(dist_m, 1) + " m from the origin; geofence.max_distance_m is " +
           fmt(g.max_distance_m, -1);
  if (height_m < g.min_height_m || height_m > g.max_height_m)
    return "is at height " + fmt(height_m, 1) + " m; the geofence allows " +
           fmt(g.min_height_m, -1) + " to " + fmt(g.max_height_m, -1) + " m";
  if (s.flight_volume && !contains(*s.flight_volume, p, 1e-9))
    return "is outside corridor.flight_volume";
  return "";
}

// Checks of each point and leg: bounds, repeated points, climb angle.
RouteBuildResult check_points_and_legs(const Scenario& s) {
  if (const std::string e = bounds_error(s, s.start_ned_m); !e.empty())
    return refuse(Refusal::kOutOfBounds, "start_ned_m " + e);
  const double max_gamma_deg = s.route_limits.max_flight_path_angle_deg;
  Eigen::Vector3d prev = s.start_ned_m;
  for (size_t i = 0; i < s.path.waypoints.size(); ++i) {
    const WaypointSpec& w = s.path.waypoints[i];
    if (const std::string e = bounds_error(s, w.position_ned_m); !e.empty())
      return refuse(Refusal::kOutOfBounds, name_of(w, i) + " " + e);
    const Eigen::Vector3d leg = w.position_ned_m - prev;
    if (leg.norm() < kMinLegLength_m) {
      return refuse(Refusal::kRepeatedPoint,
                    name_of(w, i) + " repeats the point before it (" + fmt(leg.norm(), 2) +
                        " m apart; legs must be at least " + fmt(kMinLegLength_m, -1) + " m)");
    }
    const double gamma_deg = std::atan2(std::abs(leg.z()), leg.head<2>().norm()) * 180.0 / M_PI;
    if (gamma_deg > max_gamma_deg) {
      return refuse(Refusal::kClimbTooSteep,
                    "the leg to " + name_of(w, i) + " " + (leg.z() < 0.0 ? "climbs" : "descends") +
                        " at " + fmt(gamma_deg, 1) + " deg; planner.max_flight_path_angle_deg is " +
                        fmt(max_gamma_deg, -1) +
                        " (lengthen the leg or hold and change height in hover)");
    }
    prev = w.position_ned_m;
  }
  return {true, Refusal::kNone, "", {}, 0};
}

// Every turn at a point that is not a hover: a fillet of the smallest radius at the point's
// speed passes R (1 / cos(theta / 2) - 1) from the corner (theta the change of direction);
// that must fit in the point's corridor.
RouteBuildResult check_turns(const Scenario& s) {
  const auto& wps = s.path.waypoints;
  const double a_lat_mps2 = max_lateral_acc_mps2(s.route_limits);
  const double omega_radps = s.planner.omega_max_radps.minCoeff();
  for (size_t i = 0; i + 1 < wps.size(); ++i) {
    if (wps[i].hold_s > 0.0) continue;
    const Eigen::Vector3d in =
        (wps[i].position_ned_m - (i == 0 ? s.start_ned_m : wps[i - 1].position_ned_m)).normalized();
    const Eigen::Vector3d out = (wps[i + 1].position_ned_m - wps[i].position_ned_m).normalized();
    const double theta = std::acos(std::clamp(in.dot(out), -1.0, 1.0));
    const double sec_minus_1 = 1.0 / std::max(1e-9, std::cos(0.5 * theta)) - 1.0;
    const double v = speed_through_mps(s, wps[i]);
    const double offset_m = min_turn_radius_m(v, s.route_limits, s.planner) * sec_minus_1;
    const double w = half_width_m(s, wps[i]);
    if (offset_m <= w) continue;
    // The fastest speed whose turn fits: R(V) = w / (sec - 1), R(V) = max(V^2 / a, V / omega).
    const double r_fit = w / sec_minus_1;
    const double v_fit = std::min(std::sqrt(r_fit * a_lat_mps2), r_fit * omega_radps);
    return refuse(Refusal::kTurnTooTight,
                  name_of(wps[i], i) + ": a " + fmt(theta * 180.0 / M_PI, 0) + " deg turn at " +
                      fmt(v, 1) + " m/s passes " + fmt(offset_m, 1) +
                      " m from the point, its corridor half-width is " + fmt(w, -1) +
                      " m (fits at speed_mps <= " + fmt(v_fit, 1) +
                      ", or widen the corridor, or hold_s)");
  }
  return {true, Refusal::kNone, "", {}, 0};
}

// Box around c oriented along the unit direction d: +-half_width_m along d and across it
// (horizontal), +-half_height_m across d in its vertical plane.
HPolytope oriented_box(const Eigen::Vector3d& c, const Eigen::Vector3d& d, double half_width_m,
                       double half_height_m) {
  const Eigen::Vector3d across = Eigen::Vector3d(-d.y(), d.x(), 0.0).normalized();
  const Eigen::Vector3d up = d.cross(across);
  HPolytope p;
  p.a.resize(6, 3);
  p.b.resize(6);
  p.a << across.transpose(), -across.transpose(), up.transpose(), -up.transpose(), d.transpose(),
      -d.transpose();
  p.b << across.dot(c) + half_width_m, -across.dot(c) + half_width_m, up.dot(c) + half_height_m,
      -up.dot(c) + half_height_m, d.dot(c) + half_width_m, -d.dot(c) + half_width_m;
  return p;
}

HPolytope cut_by_flight_volume(const Scenario& s, HPolytope p) {
  return s.flight_volume ? intersect(p, *s.flight_volume) : p;
}

// Speed of the initial guess at each point of points[first..last]: at rest at both ends, at most
// the point's speed limit, reachable from its neighbours within the tangential bounds
// (forward pass on acceleration, backward pass on deceleration).
std::vector<double> guess_point_speeds(const Scenario& s, const std::vector<Eigen::Vector3d>& pts,
                                       size_t first, size_t last) {
  const double acc = kGuessAccFrac * s.planner.a_max_mps2,
               dec = kGuessAccFrac * s.planner.a_min_mps2;
  std::vector<double> v(last - first + 1, 0.0);
  for (size_t i = first + 1; i < last; ++i) {
    const double leg_m = (pts[i] - pts[i - 1]).norm();
    v[i - first] = std::min(kGuessSpeedFrac * speed_through_mps(s, s.path.waypoints[i - 1]),
                            std::sqrt(v[i - 1 - first] * v[i - 1 - first] + 2.0 * acc * leg_m));
  }
  for (size_t i = last - 1; i > first; --i) {
    const double leg_m = (pts[i + 1] - pts[i]).norm();
    v[i - first] =
        std::min(v[i - first], std::sqrt(v[i + 1 - first] * v[i + 1 - first] + 2.0 * dec * leg_m));
  }
  return v;
}

// Rest-to-rest problem through points[first..last] (indices into the route with the start at
// 0; the waypoint i is at i + 1).
RouteSegment segment_problem(const Scenario& s, const std::vector<Eigen::Vector3d>& pts,
                             size_t first, size_t last) {
  RouteSegment seg;
  PlanProblem& p = seg.problem;
  struct PointLimit {
    size_t first_piece_after;  // index of the piece that starts at the point
    double speed_mps;
  };
  std::vector<PointLimit> limits;
  p.start_ned_m = pts[first];
  p.end_ned_m = pts[last];
  const std::vector<double> v_guess = guess_point_speeds(s, pts, first, last);
  const double v_max = s.planner.v_max_mps;
  const double half_height_m = s.corridor_half_size_m.z();
  for (size_t i = first + 1; i <= last; ++i) {
    const WaypointSpec& w = s.path.waypoints[i - 1];
    const double width_m = half_width_m(s, w);
    const TrapezoidProfile prof = initial_guess_profile((pts[i] - pts[i - 1]).norm(), s.planner,
                                                        v_guess[i - 1 - first], v_guess[i - first]);
    // Capped (before rounding) just past what a trajectory can carry: make_route refuses the
    // route anyway, and a typo cannot ask for millions of pieces.
    const double pieces =
        std::min(prof.total_s() / s.piece_duration_s, trajectory::kMaxPieces + 1.0);
    const int n = std::max(1, static_cast<int>(std::lround(pieces)));
    const Eigen::Vector3d dir = (pts[i] - pts[i - 1]).normalized();
    for (int k = 1; k < n; ++k) {
      const double f = prof.distance_at(prof.total_s() * k / n) / prof.length_m;
      const Eigen::Vector3d q = pts[i - 1] + f * (pts[i] - pts[i - 1]);
      p.waypoints_ned_m.push_back(q);
      p.corridors.push_back(cut_by_flight_volume(s, oriented_box(q, dir, width_m, half_height_m)));
    }
    p.initial_durations_s.insert(p.initial_durations_s.end(), static_cast<size_t>(n),
                                 std::max(0.05, prof.total_s() / n));
    if (i < last) {
      limits.push_back({p.initial_durations_s.size(), speed_through_mps(s, w)});
      const Eigen::Vector3d half(width_m, width_m, half_height_m);
      p.waypoints_ned_m.push_back(pts[i]);
      p.corridors.push_back(cut_by_flight_volume(s, box_polytope(pts[i] - half, pts[i] + half)));
    }
  }
  // A point's speed limit is checked on the two pieces that meet at it and enforced one piece
  // further on each side: the sampled penalty cannot hold a bound up to a step in the bound (the
  // speed rises right after the last bounded sample), so the step lies outside the checked span.
  const size_t pieces = p.initial_durations_s.size();
  p.piece_speed_max_mps.assign(pieces, v_max);
  seg.piece_speed_check_mps.assign(pieces, v_max);
  for (const PointLimit& l : limits) {
    const size_t after = l.first_piece_after;
    for (size_t k = after >= 2 ? after - 2 : 0; k < std::min(pieces, after + 2); ++k) {
      p.piece_speed_max_mps[k] = std::min(p.piece_speed_max_mps[k], l.speed_mps);
      if (k + 1 >= after && k <= after)
        seg.piece_speed_check_mps[k] = std::min(seg.piece_speed_check_mps[k], l.speed_mps);
    }
  }
  return seg;
}

RouteBuildResult build_waypoint_route(const Scenario& s) {
  if (RouteBuildResult c = check_points_and_legs(s); !c.ok) return c;
  if (RouteBuildResult c = check_turns(s); !c.ok) return c;
  std::vector<Eigen::Vector3d> pts{s.start_ned_m};
  for (const WaypointSpec& w : s.path.waypoints) pts.push_back(w.position_ned_m);
  RouteBuildResult r;
  size_t first = 0;
  for (size_t i = 1; i < pts.size(); ++i) {
    const double hold_s = s.path.waypoints[i - 1].hold_s;
    if (hold_s <= 0.0 && i + 1 < pts.size()) continue;
    RouteSegment seg = segment_problem(s, pts, first, i);
    seg.hold_after_s = hold_s;
    r.num_pieces += static_cast<int>(seg.problem.initial_durations_s.size()) + (hold_s > 0.0);
    r.segments.push_back(std::move(seg));
    first = i;
    if (r.num_pieces > trajectory::kMaxPieces) break;
  }
  if (r.num_pieces > trajectory::kMaxPieces) {
    return refuse(Refusal::kTooManyPieces,
                  "the route needs " + std::to_string(r.num_pieces) +
                      " trajectory pieces (legs cut every planner.piece_duration_s = " +
                      fmt(s.piece_duration_s, -1) +
                      " s, one per hold); a trajectory carries at most " +
                      std::to_string(trajectory::kMaxPieces) + ": split the mission");
  }
  r.ok = true;
  return r;
}

// Folds the per-piece speed bounds of a route into m.speed (the 1 kHz check of
// evaluate_trajectory knows only v_max_mps).
void check_piece_speeds(const trajectory::PolyTrajectory& traj,
                        const std::vector<double>& bound_mps, double v_max_mps,
                        TrajectoryMetrics* m) {
  constexpr double kRate_hz = 1000.0;
  for (int i = 0; i < traj.num_pieces() && static_cast<size_t>(i) < bound_mps.size(); ++i) {
    const auto& piece = traj.piece(i);
    const double dur = piece.duration_s, v_max = bound_mps[static_cast<size_t>(i)];
    if (v_max >= v_max_mps) continue;  // evaluate_trajectory checked it
    const int n = std::max(1, static_cast<int>(std::ceil(dur * kRate_hz)));
    for (int k = 0; k <= n; ++k) {
      const double v = trajectory::evaluate_piece(piece.coeffs, dur * k / n, 1).norm();
      m->speed.abs = std::max(m->speed.abs, v - v_max);
      m->speed.frac = std::max(m->speed.frac, (v - v_max) / v_max);
    }
  }
  m->max_violation_frac = std::max(m->max_violation_frac, m->speed.frac);
}

// The worst violated bound, for the refusal.
std::string worst_violation(const TrajectoryMetrics& m) {
  const std::pair<const char*, double> all[] = {{"speed", m.speed.frac},
                                                {"tangential acceleration", m.tangential_acc.frac},
                                                {"body rate x", m.omega_x.frac},
                                                {"body rate y", m.omega_y.frac},
                                                {"body rate z", m.omega_z.frac}};
  const auto* worst =
      std::max_element(std::begin(all), std::end(all),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
  return std::string(worst->first) + " bound exceeded by " + fmt(100.0 * worst->second, 1) + " %";
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A plan stopped by the relative-decrease rule whose 1 kHz check fails is continued from where it
// stopped with a 10x tighter rule, at most this many times: cheap plans stay cheap, and a plan
// the loose rule stopped short of the bounds gets the iterations it needs.
constexpr int kPolishRounds = 2;

// Round 0: plans the segment from its initial guess; later rounds: from `previous` (its piece
// boundaries and durations), with lbfgs.delta divided by 10 per round.
PlanResult plan_segment(const RouteSegment& seg, const PlannerConfig& base, int round,
                        double budget_ms, const trajectory::PolyTrajectory& previous) {
  PlannerConfig cfg = base;
  cfg.time_budget_ms = budget_ms;
  cfg.lbfgs.delta = base.lbfgs.delta * std::pow(0.1, round);
  if (round == 0) return plan(seg.problem, cfg, false);
  PlanProblem warm = seg.problem;
  double t_s = 0.0;
  for (int i = 0; i < previous.num_pieces(); ++i) {
    warm.initial_durations_s[static_cast<size_t>(i)] = previous.piece(i).duration_s;
    t_s += previous.piece(i).duration_s;
    if (i + 1 < previous.num_pieces())
      warm.waypoints_ned_m[static_cast<size_t>(i)] = previous.position(t_s);
  }
  return plan(warm, cfg, false);
}

// The segments' trajectories and the hovers between them in `out`, with the status, counts and
// the 1 kHz check of the whole.
void join_segments(const Scenario& s, const RouteBuildResult& route,
                   const std::vector<PlanResult>& plans, PlanResult* out) {
  out->trajectory.clear();
  out->iterations = out->evaluations = 0;
  out->cost = 0.0;
  std::vector<double> piece_bounds;
  for (size_t k = 0; k < plans.size(); ++k) {
    const PlanResult& r = plans[k];
    const RouteSegment& seg = route.segments[k];
    for (int i = 0; i < r.trajectory.num_pieces(); ++i) {
      out->trajectory.push_back(r.trajectory.piece(i).duration_s, r.trajectory.piece(i).coeffs);
      const std::vector<double>& b = seg.piece_speed_check_mps;
      piece_bounds.push_back(b.empty() ? s.planner.v_max_mps : b[static_cast<size_t>(i)]);
    }
    if (seg.hold_after_s > 0.0) {
      trajectory::PieceCoeffs c = trajectory::PieceCoeffs::Zero();
      c.row(0) = seg.problem.end_ned_m.transpose();
      out->trajectory.push_back(seg.hold_after_s, c);
      piece_bounds.push_back(s.planner.v_max_mps);
    }
    // The first segment's status, unless a later one stopped for a worse reason.
    const bool normal_stop =
        r.status == lbfgs::Status::kConverged || r.status == lbfgs::Status::kStopByPast;
    if (k == 0 || !normal_stop) out->status = r.status;
    out->iterations += r.iterations;
    out->evaluations += r.evaluations;
    out->cost += r.cost;
  }
  out->metrics = evaluate_trajectory(out->trajectory, s.planner);
  check_piece_speeds(out->trajectory, piece_bounds, s.planner.v_max_mps, &out->metrics);
}

}  // namespace

double min_turn_radius_m(double speed_mps, const RouteLimits& limits, const PlannerConfig& cfg) {
  const double a_lat_mps2 = max_lateral_acc_mps2(limits);
  return std::max(speed_mps * speed_mps / a_lat_mps2, speed_mps / cfg.omega_max_radps.minCoeff());
}

RouteBuildResult make_route(const Scenario& s) {
  if (s.path.type == PathType::kWaypoints) {
    if (s.path.waypoints.empty())
      return refuse(Refusal::kInvalidInput, "the route has no waypoints");
    return build_waypoint_route(s);
  }
  ProblemBuildResult pb = make_problem(s);
  if (!pb.ok) return refuse(Refusal::kOutOfBounds, pb.error);
  RouteBuildResult r;
  r.num_pieces = std::max<int>(1, static_cast<int>(pb.problem.waypoints_ned_m.size()) + 1);
  r.segments.push_back({std::move(pb.problem), 0.0, {}});
  r.ok = true;
  return r;
}

PlanResult plan_scenario(const Scenario& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0_ms = thread_cpu_time_ms();
  PlanResult out;
  auto refused = [&](Refusal why, std::string msg) {
    out.ok = false;
    out.refusal = why;
    out.error = std::move(msg);
    out.trajectory.clear();
    out.plan_ms = ms_since(t0);
    return out;
  };
  const RouteBuildResult route = make_route(s);
  if (!route.ok) return refused(route.refusal, route.error);
  std::vector<PlanResult> seg_plans(route.segments.size());
  for (int round = 0; round <= kPolishRounds; ++round) {
    for (size_t k = 0; k < route.segments.size(); ++k) {
      PlanResult& r = seg_plans[k];
      if (round > 0 && r.status != lbfgs::Status::kStopByPast) continue;
      const double budget_ms = s.planner.time_budget_ms > 0.0
                                   ? s.planner.time_budget_ms - (thread_cpu_time_ms() - cpu0_ms)
                                   : 0.0;
      if (s.planner.time_budget_ms > 0.0 && budget_ms <= 0.0) r.refusal = Refusal::kTimeBudget;
      const int iterations = r.iterations, evaluations = r.evaluations;
      if (r.refusal != Refusal::kTimeBudget)
        r = plan_segment(route.segments[k], s.planner, round, budget_ms, r.trajectory);
      r.iterations += iterations;
      r.evaluations += evaluations;
      if (r.ok) continue;
      if (r.refusal == Refusal::kTimeBudget)
        return refused(r.refusal, "planning exceeded its CPU-time budget of " +
                                      fmt(s.planner.time_budget_ms, -1) + " ms");
      const std::string where =
          route.segments.size() > 1 ? "segment " + std::to_string(k + 1) + ": " : "";
      return refused(r.refusal, where + r.error);
    }
    out.plan_ms = ms_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    join_segments(s, route, seg_plans, &out);
    out.check_ms = ms_since(t1);
    if (out.metrics.max_violation_frac <= kMaxAcceptedViolationFrac) break;
  }
  if (out.metrics.max_violation_frac > kMaxAcceptedViolationFrac) {
    // Refused, with the metrics kept for the report.
    out.ok = false;
    out.refusal = Refusal::kConstraintViolation;
    out.error = "the route cannot be flown within the bounds: " + worst_violation(out.metrics) +
                " (at most " + fmt(100.0 * kMaxAcceptedViolationFrac, -1) +
                " % accepted); slow down, widen the corridors or add holds";
    out.trajectory.clear();
    return out;
  }
  out.ok = true;
  out.refusal = Refusal::kNone;
  return out;
}

}  // namespace apflight::planner
