// SPDX-License-Identifier: BSD-3-Clause
#include "planner/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <string>

#include "minco/minco_s4.hpp"
#include "planner/planning_cost.hpp"
#include "planner/speed_profile.hpp"
#include "validation/checks.hpp"

namespace apflight::planner {

using detail::PlanningCost;

namespace {

using validation::positive;

std::string format_g(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::vector<double> trapezoid_durations(const PlanProblem& p, const PlannerConfig& cfg) {
  std::vector<Eigen::Vector3d> pts;
  pts.push_back(p.start_ned_m);
  for (const auto& w : p.waypoints_ned_m) pts.push_back(w);
  pts.push_back(p.end_ned_m);
  std::vector<double> arc(pts.size(), 0.0);
  double length_m = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) {
    length_m += (pts[i] - pts[i - 1]).norm();
    arc[i] = length_m;
  }
  const TrapezoidProfile prof(length_m, 0.9 * cfg.v_max_mps, 0.8 * cfg.a_max_mps2,
                              0.8 * cfg.a_min_mps2);
  std::vector<double> d;
  double prev = 0.0;
  for (size_t i = 1; i < pts.size(); ++i) {
    const double t = prof.time_at_distance(arc[i]);
    d.push_back(std::max(0.05, t - prev));
    prev = t;
  }
  return d;
}

}  // namespace

double thread_cpu_time_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

const char* to_string(Refusal r) {
  switch (r) {
    case Refusal::kNone: return "none";
    case Refusal::kInvalidInput: return "invalid_input";
    case Refusal::kOutOfBounds: return "out_of_bounds";
    case Refusal::kRepeatedPoint: return "repeated_point";
    case Refusal::kTurnTooTight: return "turn_too_tight";
    case Refusal::kClimbTooSteep: return "climb_too_steep";
    case Refusal::kTooManyPieces: return "too_many_pieces";
    case Refusal::kConstraintViolation: return "constraint_violation";
    case Refusal::kTimeBudget: return "time_budget";
    case Refusal::kNotConverged: return "not_converged";
  }
  return "unknown";
}

std::string validate(const PlannerConfig& c) {
  if (!positive(c.v_max_mps)) return "v_max_mps must be a positive finite number";
  if (!positive(c.a_max_mps2)) return "a_max_mps2 must be a positive finite number";
  if (!positive(c.a_min_mps2)) return "a_min_mps2 must be a positive finite number";
  for (int i = 0; i < 3; ++i) {
    if (!positive(c.omega_max_radps(i)))
      return "omega_max_radps entries must be positive and finite";
  }
  if (!std::isfinite(c.time_weight) || c.time_weight < 0.0) return "time_weight must be >= 0";
  if (c.samples_per_piece < 2 || c.samples_per_piece > 1000)
    return "samples_per_piece must be in 2..1000";
  if (!positive(c.weight_speed) || !positive(c.weight_tangential_acc) ||
      !positive(c.weight_omega)) {
    return "penalty weights must be positive and finite";
  }
  if (!positive(c.penalty_smoothing)) return "penalty_smoothing must be positive";
  if (!std::isfinite(c.constraint_margin) || c.constraint_margin < 0.0 ||
      c.constraint_margin >= 0.5) {
    return "constraint_margin must be in [0, 0.5)";
  }
  if (!positive(c.corridor_norm_weight)) return "corridor_norm_weight must be positive";
  if (!flatness::is_valid(c.flatness)) return "flatness configuration is invalid";
  if (!c.wind_ned_mps.allFinite() || !(c.wind_ned_mps.norm() <= kMaxWindSpeed_mps)) {
    return "wind_ned_mps must be finite with magnitude <= " + format_g(kMaxWindSpeed_mps) + " m/s";
  }
  if (c.lbfgs.max_iterations < 1 || c.lbfgs.mem_size < 1) return "lbfgs parameters are invalid";
  if (!std::isfinite(c.time_budget_ms) || c.time_budget_ms < 0.0)
    return "time_budget_ms must be >= 0 (0: no budget)";
  return "";
}

TrajectoryMetrics evaluate_trajectory(const trajectory::PolyTrajectory& traj,
                                      const PlannerConfig& cfg, double rate_hz) {
  TrajectoryMetrics m;
  if (traj.empty() || !(rate_hz > 0.0)) return m;
  const double total = traj.total_duration_s();
  const int n = static_cast<int>(std::ceil(total * rate_hz));
  m.total_time_s = total;
  m.min_alpha_rad = std::numeric_limits<double>::infinity();
  std::vector<double> speed(static_cast<size_t>(n) + 1);
  auto track = [](ConstraintViolation* cv, double abs, double frac) {
    cv->abs = std::max(cv->abs, abs);
    cv->frac = std::max(cv->frac, frac);
  };
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(total, k / rate_hz);
    const auto s = traj.sample(t);
    // Air-frame flatness map (as in PlanningCost::sample_penalty): air velocity v - w, ground
    // acceleration and jerk (constant wind).
    const Eigen::Vector3d v_air = s.velocity_mps - cfg.wind_ned_mps;
    const auto st =
        flatness::forward<double>(v_air, s.acceleration_mps2, s.jerk_mps3, cfg.flatness);
    // Speed bound and transitions on the ground speed (V_max is the user's cruise speed).
    const double vel = s.velocity_mps.norm();
    speed[static_cast<size_t>(k)] = vel;
    m.peak_speed_mps = std::max(m.peak_speed_mps, vel);
    m.peak_airspeed_mps = std::max(m.peak_airspeed_mps, v_air.norm());
    track(&m.speed, vel - cfg.v_max_mps, (vel - cfg.v_max_mps) / cfg.v_max_mps);
    const double at = st.tangential_acc_mps2;
    m.peak_tangential_acc_mps2 = std::max(m.peak_tangential_acc_mps2, at);
    m.min_tangential_acc_mps2 = std::min(m.min_tangential_acc_mps2, at);
    track(&m.tangential_acc, at - cfg.a_max_mps2, (at - cfg.a_max_mps2) / cfg.a_max_mps2);
    track(&m.tangential_acc, -cfg.a_min_mps2 - at, (-cfg.a_min_mps2 - at) / cfg.a_min_mps2);
    ConstraintViolation* om[3] = {&m.omega_x, &m.omega_y, &m.omega_z};
    for (int i = 0; i < 3; ++i) {
      const double w = std::abs(st.omega_b_radps(i));
      m.peak_abs_omega_radps(i) = std::max(m.peak_abs_omega_radps(i), w);
      track(om[i], w - cfg.omega_max_radps(i),
            (w - cfg.omega_max_radps(i)) / cfg.omega_max_radps(i));
    }
    m.min_alpha_rad = std::min(m.min_alpha_rad, st.alpha_rad);
  }
  m.num_samples = n + 1;
  const double thr = 0.9 * m.peak_speed_mps;
  if (m.peak_speed_mps > 1e-6) {
    int first = 0, last = n;
    while (first < n && speed[static_cast<size_t>(first)] < thr) ++first;
    while (last > 0 && speed[static_cast<size_t>(last)] < thr) --last;
    m.forward_transition_s = std::min(total, first / rate_hz);
    m.backward_transition_s = std::max(0.0, total - last / rate_hz);
  }
  m.max_violation_frac = std::max(
      {m.speed.frac, m.tangential_acc.frac, m.omega_x.frac, m.omega_y.frac, m.omega_z.frac});
  return m;
}

PlanResult plan(const PlanProblem& problem, const PlannerConfig& cfg, bool dense_check) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0_ms = thread_cpu_time_ms();
  PlanResult r;
  auto finish = [&](PlanResult& res) -> PlanResult& {
    res.plan_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return res;
  };
  auto fail = [&](std::string msg, Refusal why = Refusal::kInvalidInput) {
    r.ok = false;
    r.error = std::move(msg);
    r.refusal = why;
    r.trajectory.clear();
    return finish(r);
  };
  if (const std::string e = validate(cfg); !e.empty()) return fail("planner config: " + e);
  if (!problem.start_ned_m.allFinite() || !problem.end_ned_m.allFinite()) {
    return fail("start/end position is not finite");
  }
  const bool start_at_rest = problem.start_velocity_mps.isZero(0.0) &&
                             problem.start_acceleration_mps2.isZero(0.0) &&
                             problem.start_jerk_mps3.isZero(0.0);
  if (!problem.start_velocity_mps.allFinite() || !problem.start_acceleration_mps2.allFinite() ||
      !problem.start_jerk_mps3.allFinite()) {
    return fail("start velocity/acceleration/jerk is not finite");
  }
  const size_t nw = problem.waypoints_ned_m.size();
  if (nw + 1 > static_cast<size_t>(trajectory::kMaxPieces))
    return fail("more than 64 pieces requested", Refusal::kTooManyPieces);
  if (problem.corridors.size() != nw)
    return fail("need exactly one corridor per intermediate waypoint");
  if (nw == 0 && start_at_rest && (problem.start_ned_m - problem.end_ned_m).norm() < 1e-9) {
    // Hover: nothing to optimise, the vehicle holds the start point.
    if (!std::isfinite(problem.hover_duration_s) || problem.hover_duration_s <= 0.0 ||
        problem.hover_duration_s > trajectory::kMaxPieceDuration_s) {
      return fail("hover_duration_s must be in (0, 3600]");
    }
    trajectory::PieceCoeffs c = trajectory::PieceCoeffs::Zero();
    c.row(0) = problem.start_ned_m.transpose();
    r.trajectory.push_back(problem.hover_duration_s, c);
    r.status = lbfgs::Status::kConverged;
    r.ok = true;
    finish(r);
    if (dense_check) r.metrics = evaluate_trajectory(r.trajectory, cfg);
    return r;
  }
  std::vector<CorridorMap> maps;
  for (size_t i = 0; i < nw; ++i) {
    const auto& w = problem.waypoints_ned_m[i];
    if (!w.allFinite()) return fail("waypoint " + std::to_string(i) + " is not finite");
    if (!contains(problem.corridors[i], w, 1e-6)) {
      return fail("waypoint " + std::to_string(i) + " lies outside its corridor");
    }
    Eigen::Matrix3Xd v = enumerate_vertices(problem.corridors[i]);
    if (v.cols() == 0)
      return fail("corridor " + std::to_string(i) + " is empty, unbounded or flat");
    maps.emplace_back(std::move(v));
  }
  std::vector<double> durations = problem.initial_durations_s;
  if (durations.empty()) durations = trapezoid_durations(problem, cfg);
  if (durations.size() != nw + 1) return fail("need one initial duration per piece");
  for (double d : durations) {
    if (!std::isfinite(d) || d <= 0.0) return fail("initial durations must be positive and finite");
  }
  if (!problem.piece_speed_max_mps.empty()) {
    if (problem.piece_speed_max_mps.size() != nw + 1)
      return fail("need one piece speed bound per piece (or none)");
    for (double v : problem.piece_speed_max_mps) {
      if (!std::isfinite(v) || v <= 0.0 || v > cfg.v_max_mps)
        return fail("piece speed bounds must be in (0, v_max_mps]");
    }
  }

  PlanningCost cost(problem, cfg, std::move(maps));
  Eigen::VectorXd x = cost.initial_point(problem, durations);
  // Past the budget every evaluation is +inf: the line search fails at once and L-BFGS returns.
  bool over_budget = false;
  const auto cost_fn = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    if (cfg.time_budget_ms > 0.0 && !over_budget)
      over_budget = thread_cpu_time_ms() - cpu0_ms > cfg.time_budget_ms;
    if (over_budget) {
      g.setZero();
      return std::numeric_limits<double>::infinity();
    }
    return cost(xx, g);
  };
  const auto res = lbfgs::minimize(x, cost_fn, cfg.lbfgs);
  if (over_budget) {
    return fail("planning exceeded its CPU-time budget of " + format_g(cfg.time_budget_ms) + " ms",
                Refusal::kTimeBudget);
  }
  r.status = res.status;
  r.iterations = res.iterations;
  r.evaluations = res.evaluations;
  r.cost = res.f;
  if (res.status == lbfgs::Status::kInvalidParameters)
    return fail("L-BFGS rejected its parameters");
  if (!cost.decode(x) || !cost.spline().to_trajectory(&r.trajectory) || !r.trajectory.is_valid()) {
    return fail(std::string("optimisation produced no valid trajectory (L-BFGS: ") +
                    lbfgs::to_string(res.status) + ")",
                Refusal::kNotConverged);
  }
  if (!std::isfinite(r.cost))
    return fail("optimisation ended with a non-finite cost", Refusal::kNotConverged);
  r.ok = true;
  finish(r);
  if (dense_check) r.metrics = evaluate_trajectory(r.trajectory, cfg);
  return r;
}

bool append_box_waypoint(const Eigen::Vector3d& q, const Eigen::Vector3d& half_size_m,
                         const std::optional<HPolytope>& flight_volume, PlanProblem* p) {
  HPolytope corridor = box_polytope(q - half_size_m, q + half_size_m);
  if (flight_volume) {
    if (!contains(*flight_volume, q, 1e-9)) return false;
    corridor = intersect(corridor, *flight_volume);
  }
  p->waypoints_ned_m.push_back(q);
  p->corridors.push_back(corridor);
  return true;
}

}  // namespace apflight::planner
