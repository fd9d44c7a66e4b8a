// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Limited-memory BFGS with the Lewis-Overton weak-Wolfe line search (paper Alg. 1, lines 9-11).
//
// - Direction: two-loop recursion over the last mem_size accepted pairs (s, y), initial Hessian
//   scaling gamma = s'y / y'y of the newest pair (Nocedal & Wright, Alg. 7.4).
// - Cautious update (Li & Fukushima 2001): a pair is stored only if
//       y's > cautious_factor * |g_k|_2 * s's   (and y's > 0),
//   g_k the gradient at the start of the step. On nonconvex or nonsmooth costs this keeps the
//   implicit Hessian positive definite without damping.
// - Line search (Lewis & Overton 2013): find t with
//       Armijo    f(x + t d) <= f(x) + c1 t g'd       (c1 = f_dec_coeff)
//       curvature g(x + t d)'d >= c2 g'd              (c2 = s_curv_coeff, weak Wolfe)
//   Armijo within round-off (f(x + t d) <= f(x) + f_roundoff_rel |f(x)|) is judged on the slope
//   instead, g(x + t d)'d <= (2 c1 - 1) g'd (Hager & Zhang's approximate Wolfe condition).
//   Armijo failure -> upper bound; curvature failure -> lower bound; bisect once bracketed,
//   double while no upper bound. A non-finite f or gradient counts as an Armijo failure
//   ("step too long"). First trial step 1 (1/|d| on the first iteration or after a reset).
// - Stops: |g|_inf / max(1, |x|_inf) <= g_epsilon (kConverged); relative decrease over the last
//   `past` iterations (f_{k-past} - f_k) / max(1, |f_k|) < delta (kStopByPast, past = 0 disables);
//   max_iterations; the line search exhausting max_linesearch trials, leaving
//   [min_step, max_step] or collapsing its bracket below machine_prec (kLineSearchFailed; x is
//   then the last accepted iterate, the best point found). Non-finite cost or gradient at the
//   start point, or at every line-search trial, is kNonFiniteValue; x is never left non-finite.
// Every loop is bounded: <= max_iterations * max_linesearch + 1 cost evaluations.
//
// Set-up/planning code (not a control-loop routine): the workspace (2 n mem_size + O(n) doubles)
// is allocated once per call; no allocation inside the iterations. No exceptions.
#include <Eigen/Core>
#include <functional>

namespace apflight::lbfgs {

struct Params {
  int mem_size = 8;           // stored correction pairs, >= 1
  double g_epsilon = 1e-6;    // |g|_inf / max(1, |x|_inf) convergence tolerance, >= 0
  int past = 3;               // window of the relative-decrease test, >= 0 (0: off)
  double delta = 1e-6;        // relative decrease over `past` iterations, >= 0
  int max_iterations = 2000;  // >= 1
  int max_linesearch = 64;    // trials per line search, >= 1
  double min_step = 1e-20;    // 0 < min_step < max_step
  double max_step = 1e20;
  double f_dec_coeff = 1e-4;      // c1, 0 < c1 < c2
  double s_curv_coeff = 0.9;      // c2, c2 < 1
  double cautious_factor = 1e-6;  // >= 0
  double machine_prec = 1e-16;    // relative bracket width that ends a line search, in (0, 1)
  double f_roundoff_rel = 1e-12;  // relative error of f below which Armijo uses slopes, [0, 1)
};

enum class Status {
  kConverged,
  kStopByPast,
  kMaxIterations,
  kLineSearchFailed,
  kNonFiniteValue,
  kInvalidParameters
};

const char* to_string(Status s);

struct Result {
  Status status;
  double f;         // cost at the returned x; +inf when no finite value was obtained
  int iterations;   // accepted steps
  int evaluations;  // calls of the cost function
};

// cost(x, grad) returns f(x) and writes grad (already sized like x).
using CostFunction = std::function<double(const Eigen::VectorXd&, Eigen::VectorXd&)>;

// True when every parameter is in its documented range.
bool is_valid(const Params& p);

// Minimises cost from x (in/out). Invalid parameters, an empty x or a non-finite x:
// kInvalidParameters without calling cost.
Result minimize(Eigen::VectorXd& x, const CostFunction& cost, const Params& p = {});

}  // namespace apflight::lbfgs
