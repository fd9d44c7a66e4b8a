// SPDX-License-Identifier: BSD-3-Clause
#include "lbfgs/lbfgs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apflight::lbfgs {

const char* to_string(Status s) {
  switch (s) {
    case Status::kConverged: return "converged";
    case Status::kStopByPast: return "stop_by_past";
    case Status::kMaxIterations: return "max_iterations";
    case Status::kLineSearchFailed: return "line_search_failed";
    case Status::kNonFiniteValue: return "non_finite_value";
    case Status::kInvalidParameters: return "invalid_parameters";
  }
  return "unknown";
}

bool is_valid(const Params& p) {
  const double reals[] = {p.g_epsilon,       p.delta,        p.min_step,
                          p.max_step,        p.f_dec_coeff,  p.s_curv_coeff,
                          p.cautious_factor, p.machine_prec, p.f_roundoff_rel};
  for (double r : reals) {
    if (!std::isfinite(r)) return false;
  }
  return p.mem_size >= 1 && p.g_epsilon >= 0.0 && p.past >= 0 && p.delta >= 0.0 &&
         p.max_iterations >= 1 && p.max_linesearch >= 1 && p.min_step > 0.0 &&
         p.max_step > p.min_step && p.f_dec_coeff > 0.0 && p.s_curv_coeff > p.f_dec_coeff &&
         p.s_curv_coeff < 1.0 && p.cautious_factor >= 0.0 && p.machine_prec > 0.0 &&
         p.machine_prec < 1.0 && p.f_roundoff_rel >= 0.0 && p.f_roundoff_rel < 1.0;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool finite_eval(double f, const Eigen::VectorXd& g) {
  return std::isfinite(f) && g.allFinite();
}

double scaled_gradient(const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
  return g.lpNorm<Eigen::Infinity>() / std::max(1.0, x.lpNorm<Eigen::Infinity>());
}

enum class SearchOutcome { kSuccess, kFailed, kAllNonFinite };

// Lewis-Overton weak-Wolfe bracketing/bisection from (x0, f0, g0) along d, first trial `step`.
// On success x, f, g hold the accepted point and `step` the accepted step length.
SearchOutcome weak_wolfe(Eigen::VectorXd& x, double& f, Eigen::VectorXd& g,
                         const Eigen::VectorXd& x0, double f0, const Eigen::VectorXd& g0,
                         const Eigen::VectorXd& d, double& step, const CostFunction& cost,
                         const Params& p, int& evaluations) {
  const double dg0 = g0.dot(d);
  double lo = 0.0;
  double hi = kInf;
  double t = std::clamp(step, p.min_step, p.max_step);
  bool any_finite = false;  // a finite value at a point other than x0
  for (int trial = 0; trial < p.max_linesearch; ++trial) {
    x = x0 + t * d;
    f = cost(x, g);
    ++evaluations;
    const bool finite = finite_eval(f, g);
    any_finite = any_finite || (finite && x != x0);
    const double dg = g.dot(d);
    // Near a minimiser the decrease c1 t g'd sinks below the round-off in f and Armijo can no
    // longer be judged on values: then the approximate Wolfe test of Hager & Zhang (2005)
    // judges it on the slope, g(x + t d)'d <= (2 c1 - 1) g'd (equivalent on a quadratic).
    const bool armijo =
        f <= f0 + p.f_dec_coeff * t * dg0 ||
        (f <= f0 + p.f_roundoff_rel * std::abs(f0) && dg <= (2.0 * p.f_dec_coeff - 1.0) * dg0);
    if (!finite || !armijo) {
      hi = t;
    } else if (dg < p.s_curv_coeff * dg0) {
      lo = t;
    } else {
      step = t;
      return SearchOutcome::kSuccess;
    }
    if (hi < kInf) {
      // Bracket collapsed (relative width, or no representable midpoint): no progress possible.
      if (hi - lo <= p.machine_prec * hi) break;
      t = 0.5 * (lo + hi);
      if (t <= lo || t >= hi || t < p.min_step) break;
    } else {
      if (t >= p.max_step) break;
      t = std::min(2.0 * t, p.max_step);
    }
  }
  return any_finite ? SearchOutcome::kFailed : SearchOutcome::kAllNonFinite;
}

}  // namespace

Result minimize(Eigen::VectorXd& x, const CostFunction& cost, const Params& p) {
  Result res{Status::kInvalidParameters, kInf, 0, 0};
  if (!is_valid(p) || x.size() == 0 || !x.allFinite() || !cost) return res;

  const Eigen::Index n = x.size();
  const int m = p.mem_size;
  // Workspace, allocated once.
  Eigen::VectorXd g(n), x0(n), g0(n), d(n);
  Eigen::MatrixXd s_mem(n, m), y_mem(n, m);
  Eigen::VectorXd rho(m), alpha(m);
  Eigen::VectorXd f_hist(std::max(p.past, 1));

  double f = cost(x, g);
  res.evaluations = 1;
  if (g.size() != n) return res;  // the cost resized the gradient: a caller error
  if (!finite_eval(f, g)) {
    res.status = Status::kNonFiniteValue;
    return res;
  }
  res.f = f;
  if (scaled_gradient(x, g) <= p.g_epsilon) {
    res.status = Status::kConverged;
    return res;
  }

  int stored = 0;  // valid pairs in the ring buffer
  int newest = -1;
  d = -g;
  double step = 1.0 / d.norm();
  if (p.past > 0) f_hist(0) = f;

  for (int k = 1; k <= p.max_iterations; ++k) {
    x0 = x;
    g0 = g;
    const double f0 = f;
    if (!(g.dot(d) < 0.0)) {  // round-off made d uphill: restart from steepest descent
      stored = 0;
      d = -g;
      step = 1.0 / d.norm();
    }
    const SearchOutcome ls = weak_wolfe(x, f, g, x0, f0, g0, d, step, cost, p, res.evaluations);
    if (ls != SearchOutcome::kSuccess) {
      x = x0;
      g = g0;
      res.f = f0;
      res.status =
          ls == SearchOutcome::kAllNonFinite ? Status::kNonFiniteValue : Status::kLineSearchFailed;
      return res;
    }
    res.iterations = k;
    res.f = f;

    if (scaled_gradient(x, g) <= p.g_epsilon) {
      res.status = Status::kConverged;
      return res;
    }
    if (p.past > 0) {
      const int slot = k % p.past;
      if (k >= p.past && (f_hist(slot) - f) / std::max(1.0, std::abs(f)) < p.delta) {
        res.status = Status::kStopByPast;
        return res;
      }
      f_hist(slot) = f;
    }

    // Cautious pair update (Li-Fukushima).
    const double ys = (g - g0).dot(x - x0);
    const double ss = (x - x0).squaredNorm();
    if (ys > 0.0 && ys > p.cautious_factor * g0.norm() * ss) {
      newest = (newest + 1) % m;
      s_mem.col(newest) = x - x0;
      y_mem.col(newest) = g - g0;
      rho(newest) = 1.0 / ys;
      stored = std::min(stored + 1, m);
    }

    // Two-loop recursion: d = -H g.
    d = -g;
    if (stored > 0) {
      for (int i = 0; i < stored; ++i) {
        const int c = (newest - i + m) % m;
        alpha(c) = rho(c) * s_mem.col(c).dot(d);
        d -= alpha(c) * y_mem.col(c);
      }
      d *= 1.0 / (rho(newest) * y_mem.col(newest).squaredNorm());  // gamma = s'y / y'y
      for (int i = stored - 1; i >= 0; --i) {
        const int c = (newest - i + m) % m;
        const double beta = rho(c) * y_mem.col(c).dot(d);
        d += (alpha(c) - beta) * s_mem.col(c);
      }
      step = 1.0;
    } else {
      step = 1.0 / d.norm();
    }
  }
  res.status = Status::kMaxIterations;
  return res;
}

}  // namespace apflight::lbfgs
