// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Primal-dual interior-point solver (Mehrotra predictor-corrector) for the OCP-structured QP of
// qp/ocp_qp.hpp. Each Newton system is solved by a Riccati recursion over the stages.
//
// Formulation (one bound of one element v of u_k or x_k; sigma = +1 lower, -1 upper):
//   hard:  sigma (v - bound) - t = 0,            t >= 0, multiplier lam >= 0
//   soft:  sigma (v - bound) + s - t = 0,        t >= 0 (lam), s >= 0 (nu),
//          slack cost z s + 0.5 Z s^2            (s is sl_k(i) for lower, su_k(i) for upper bounds)
// Only finite bounds enter the (compact) inequality list; +-inf bounds cost nothing.
// Lagrangian sign convention for the dynamics multipliers pi_k (k = 0..N-1):
//   L = cost + sum_k pi_k' (A_k x_k + B_k u_k + b_k - x_{k+1}) - sum_j lam_j (...)
// so stationarity in x_{k+1} reads  Q x + S'u + q + A_{k+1}' pi_{k+1} - pi_k - (bound terms) = 0.
//
// Newton step: the bound multipliers and t enter as diagonal terms lam/t on Q_k and R_k; soft
// slacks are eliminated analytically (diagonal w1 w2 / (w1 + w2), w1 = lam/t, w2 = Z + nu/s).
// The resulting equality-constrained QP is solved by the classic Riccati recursion
//   Ru = R~ + B'PB, Su = S + B'PA, Lu Lu' = Ru, Y = Lu^-1 Su, P <- Q~ + A'PA - Y'Y,
// which only needs Ru > 0 (P may be singular: zero cost in some state directions is fine).
// The corrector reuses the factorisation of the predictor; only the vector recursion is redone.
// Iteration count (measured on the recorded NMPC QPs, docs/performance.md):
//   - cold start at the problem's scale: soft-slack multipliers nu from their penalty (the slack
//     stationarity is zero at the start), bound multipliers lam >= |cost gradient|_inf / t;
//   - up to two of Gondzio's centrality correctors on short steps (alpha < 0.9), each one more
//     vector recursion with the same factorisation;
//   - a centring target sigma mu of at least 0.1 x tol_complementarity (see solve()).
//
// Termination (infinity norms; all absolute except stationarity):
//   stationarity  |grad_z L|  over u_k, x_1..x_N and the soft slacks, compared with
//                 tol_stationarity * max(1, |cost gradient|_inf): the rounding error of
//                 grad_z L grows with the size of its terms (and with the bound weights
//                 lam/t ~ 1/mu), so an absolute 1e-8 is unreachable on problems with large
//                 gradients (res_stationarity in IpmInfo is the absolute value)
//   equality      |A x + B u + b - x_next|
//   inequality    |sigma (v - bound) + s - t|
//   complementarity  the largest product t*lam or s*nu (the barrier parameter mu is their
//                 mean; bounding only the mean let one pair of an inactive bound keep
//                 lam ~ m * tol / t and move u_0 by 5e-6 on the recorded gust QP)
// Status and what `sol` holds afterwards:
//   kSuccess          the converged iterate.
//   kMaxIterations    the best finite iterate (smallest max of the four residuals).
//   kTimeBudget       the best finite iterate; the budget is checked after each iteration.
//   kInfeasible       unchanged. Rule: the primal residual has not converged and the current
//                     multipliers form an approximate Farkas certificate of the hard bounds and
//                     the dynamics: the largest hard-bound multiplier exceeds 1e4 (1 + |cost
//                     gradient|), the multipliers' own stationarity terms c (what remains of the
//                     Lagrangian gradient without the cost) satisfy |c|_inf <= 1e-6 * g and the
//                     dual objective of the feasibility problem g = sum pi'b + pi_0'A_0 x0 +
//                     sum lam sigma bound is positive, i.e. no point can meet all hard
//                     constraints (for every feasible z: 0 >= L_feas(z) = g + c'z). The same
//                     test with 1e-3 is applied when the iteration limit is reached.
//   kNumericalFailure unchanged (Ru not positive definite or a non-finite value appeared).
//   kInvalidInput     unchanged (N out of range, non-finite data, NaN bound, hard lb > ub,
//                     lb = +inf or ub = -inf, negative or non-finite slack weights).
// A soft lower bound above the soft upper bound is valid (the penalties trade off).
// Q_k and R_k are assumed symmetric (only their values as given are used).
//
// Flight-path safe: no heap, no exceptions, no I/O in solve(). The object is large (it holds
// all stage factorisations and three iterates): construct it once, not on a small stack.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include "qp/ocp_qp.hpp"

namespace apflight::qp {

namespace detail {
// Small fixed-size products written as column axpys / dot products: the compiler vectorises
// them fully, while Eigen's general GEMV/GEMM paths (packing, blocking, runtime dispatch) cost
// more than the arithmetic at these sizes.

// y += a x for R-vectors. Eigen picks its packet size from the vector length: for a length
// such as 17 that is not a multiple of 4 it falls back to 2-wide packets, so the multiple-of-4
// head is written separately (4-wide) from the short tail.
template <int R, class Dst, class Src>
inline void axpy(Dst&& y, const Src& x, double a) {
  constexpr int kHead = (R / 4) * 4;
  if constexpr (kHead > 0) y.template head<kHead>() += a * x.template head<kHead>();
  if constexpr (R > kHead) y.template tail<R - kHead>() += a * x.template tail<R - kHead>();
}

// y = x for R-vectors, split like axpy: a 4-wide load that follows 2-wide stores of the same
// bytes cannot be store-forwarded and stalls, so temporaries are copied the way they are used.
template <int R, class Dst, class Src>
inline void assign(Dst&& y, const Src& x) {
  constexpr int kHead = (R / 4) * 4;
  if constexpr (kHead > 0) y.template head<kHead>() = x.template head<kHead>();
  if constexpr (R > kHead) y.template tail<R - kHead>() = x.template tail<R - kHead>();
}

// x . y for R-vectors (same split as axpy)
template <int R, class X, class Y>
inline double dot(const X& x, const Y& y) {
  constexpr int kHead = (R / 4) * 4;
  double d = 0.0;
  if constexpr (kHead > 0) d = x.template head<kHead>().dot(y.template head<kHead>());
  if constexpr (R > kHead) d += x.template tail<R - kHead>().dot(y.template tail<R - kHead>());
  return d;
}

// y += M v
template <int R, int C, class V, class Y>
inline void add_mv(const Eigen::Matrix<double, R, C>& m, const V& v, Y&& y) {
  Eigen::Matrix<double, R, 1> acc;
  assign<R>(acc, y);
  for (int j = 0; j < C; ++j) axpy<R>(acc, m.col(j), v(j));
  assign<R>(y, acc);
}

// y += M' v
template <int R, int C, class V, class Y>
inline void add_mtv(const Eigen::Matrix<double, R, C>& m, const V& v, Y&& y) {
  for (int j = 0; j < C; ++j) y(j) += dot<R>(m.col(j), v);
}

// y -= M v
template <int R, int C, class V, class Y>
inline void sub_mv(const Eigen::Matrix<double, R, C>& m, const V& v, Y&& y) {
  Eigen::Matrix<double, R, 1> acc;
  assign<R>(acc, y);
  for (int j = 0; j < C; ++j) axpy<R>(acc, m.col(j), -v(j));
  assign<R>(y, acc);
}

// In-place Cholesky a = L L' of a small SPD matrix (lower triangle read and written).
// False if a pivot is not positive (or NaN).
template <int N>
inline bool cholesky_in_place(Eigen::Matrix<double, N, N>& a) {
  for (int j = 0; j < N; ++j) {
    double d = a(j, j);
    for (int l = 0; l < j; ++l) d -= a(j, l) * a(j, l);
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    a(j, j) = d;
    for (int i = j + 1; i < N; ++i) {
      double v = a(i, j);
      for (int l = 0; l < j; ++l) v -= a(i, l) * a(j, l);
      a(i, j) = v / d;
    }
  }
  return true;
}

// v <- L^-1 v (L lower triangular, as written by cholesky_in_place)
template <int N>
inline void solve_lower(const Eigen::Matrix<double, N, N>& L, Eigen::Matrix<double, N, 1>& v) {
  for (int i = 0; i < N; ++i) {
    double x = v(i);
    for (int l = 0; l < i; ++l) x -= L(i, l) * v(l);
    v(i) = x / L(i, i);
  }
}

// v <- L^-T v
template <int N>
inline void solve_lower_transposed(const Eigen::Matrix<double, N, N>& L,
                                   Eigen::Matrix<double, N, 1>& v) {
  for (int i = N - 1; i >= 0; --i) {
    double x = v(i);
    for (int l = i + 1; l < N; ++l) x -= L(l, i) * v(l);
    v(i) = x / L(i, i);
  }
}
}  // namespace detail

struct IpmSettings {
  int max_iterations = 30;
  double tol_stationarity = 1e-8, tol_equality = 1e-8, tol_inequality = 1e-8,
         tol_complementarity = 1e-8;
  double time_budget_us = 0.0;  // 0 = none; checked between iterations with a monotonic clock
  bool warm_start = false;      // use sol (x, u, slacks) as the initial primal guess
  // Dual warm start (0 = off): start the bound multipliers from those of the previous solve of
  // this solver object when the new problem has the same bound layout (a sequence of similar
  // QPs, as in real-time iteration), with every complementarity product lifted to at least this
  // value. A cold start has products ~1; the warm one starts a few decades closer to the
  // solution, so fewer iterations are needed when the active set changes little.
  double warm_start_dual_mu = 0.0;
};

struct IpmInfo {
  int iterations = 0;
  double res_stationarity = 0, res_equality = 0, res_inequality = 0, res_complementarity = 0;
  double solve_time_us = 0;
  bool dual_warm_started = false;  // started from the previous solve's multipliers
};

template <int NX, int NU, int NMAX>
class RiccatiIpm {
 public:
  using Problem = OcpQp<NX, NU, NMAX>;
  using Solution = OcpQpSolution<NX, NU, NMAX>;
  // The problem's fixed-size types, named once in OcpQp.
  using MatXX = typename Problem::MatXX;
  using MatXU = typename Problem::MatXU;
  using MatUX = typename Problem::MatUX;
  using MatUU = typename Problem::MatUU;
  using VecX = typename Problem::VecX;
  using VecU = typename Problem::VecU;

  QpStatus solve(const Problem& qp, Solution& sol, const IpmSettings& settings = {},
                 IpmInfo* info = nullptr);

  // Largest single complementarity product t*lam or s*nu of the last iterate evaluated.
  double max_complementarity() const { return max_complementarity_; }

  // Moves the saved dual warm start `stages` stages towards the start, as a real-time iteration
  // shifts its primal solution: stage k takes the multipliers of stage k + stages where both
  // stages have the same bounds, and keeps its own otherwise (the tail repeats itself).
  void shift_dual_warm_start(int stages);
  // Forgets the saved multipliers (the next solve starts cold).
  void clear_dual_warm_start() { ws_m_ = -1; }

  // Number of finite bounds (inequalities) of the last solve.
  int num_inequalities() const { return m_; }

  // Bound multipliers of the last iterate (>= 0), per stage and element; zero where no bound.
  // Valid after a solve that returned kSuccess, kMaxIterations or kTimeBudget.
  void bound_multipliers(std::array<VecU, NMAX>& lam_lbu, std::array<VecU, NMAX>& lam_ubu,
                         std::array<VecX, NMAX + 1>& lam_lbx,
                         std::array<VecX, NMAX + 1>& lam_ubx) const;

 private:
  static constexpr int kMaxIneq = 2 * NMAX * (NU + NX);
  static constexpr double kStepToBoundary = 0.995;  // fraction to boundary far from the solution
  // A longer step is taken only if no pair ends below this fraction of their mean (centrality).
  static constexpr double kMinCentrality = 1e-2;
  static constexpr double kRefineBelowMu = 1e-2;  // refine Newton steps once mu is small
  // Centrality correctors (see centrality_correctors()): at most this many per iteration, only
  // for steps shorter than kCorrectBelowStep (the long steps near the solution gain nothing).
  static constexpr int kMaxCorrectors = 2;
  static constexpr double kCorrectBelowStep = 0.9;
  static constexpr double kCorrectorStepGain = 1.5;  // trial step = min(1, gain * alpha)
  // Products at the trial step are moved into [low, high] * sigma * mu ...
  static constexpr double kCorrectorLow = 0.1, kCorrectorHigh = 10.0;
  // ... and a corrected step is kept if it gains this share of (trial step - alpha).
  static constexpr double kCorrectorAcceptance = 0.1;
  static constexpr double kInitSlack = 1.0;    // t, s (and multipliers) start at >= this
  static constexpr double kTargetFloor = 0.1;  // centring target >= this x tol_complementarity

  struct Iterate {
    std::array<VecX, NMAX + 1> x;
    std::array<VecU, NMAX> u;
    std::array<VecX, NMAX> pi;
    std::array<double, kMaxIneq> t, lam, s, nu;  // s, nu only used by soft inequalities
  };

  struct Residuals {
    double stationarity = 0, equality = 0, inequality = 0;
    double complementarity = 0;  // largest of t*lam, s*nu
    double mu = 0;               // mean of t*lam, s*nu over all pairs
    bool finite = true;
    double merit() const {
      return std::max(std::max(stationarity, equality), std::max(inequality, complementarity));
    }
  };

  static bool validate(const Problem& qp);
  void build_inequalities(const Problem& qp);
  // mu_ws > 0: dual warm start from the saved multipliers (if their layout matches).
  void initialize(const Problem& qp, const Solution& sol, bool warm, double mu_ws, Iterate& it);
  // Cold multipliers at the problem's scale: lam = max(1, |cost gradient|_inf / t), so that the
  // bound terms can balance the cost gradient from the first iteration (starting every lam at 1
  // spends the first iterations' short steps growing them to that scale).
  void scale_cold_multipliers(Iterate& it) const;
  // Cold-start multiplier nu of soft pair j: the one that zeroes the slack's stationarity
  // z + Z s - lam - nu (at least kInitSlack). At the solution nu -> z where the soft bound is
  // inactive, so the slack penalty, not the value 1, sets its scale; starting at 1 spent the
  // first iterations' short steps growing nu to it.
  double slack_multiplier(int j, double s, double lam) const {
    return std::max(kInitSlack, z_[j] + Z_[j] * s - lam);
  }
  Residuals compute_residuals(const Problem& qp, const Iterate& it);
  bool factorize(const Problem& qp, const Iterate& it);
  void analyse_sparsity(const Problem& qp);  // also copies S_k' into St_
  // out = X * A_k, skipping the exact zeros of A_k.
  void mul_a(int k, const MatXX& X, const MatXX& A, MatXX& out) const;
  void solve_newton(const Problem& qp, const Iterate& it, bool refine_step);
  void riccati_solve(int N, const Problem& qp, const std::array<VecX, NMAX + 1>& gq,
                     const std::array<VecU, NMAX>& gr, const std::array<VecX, NMAX>& rb,
                     std::array<VecX, NMAX + 1>& dx, std::array<VecU, NMAX>& du,
                     std::array<VecX, NMAX>& dpi);
  void refine(const Problem& qp);
  // Largest a in (0, cap] that keeps t, lam, s, nu + a * step non-negative.
  double max_step(const Iterate& it, double cap = 1.0) const;
  // Step length of the corrector for the current barrier parameter mu (see the definition).
  double step_length(const Iterate& it, double mu) const;
  // Gondzio's multiple centrality correctors: each re-solves the Newton system with the same
  // factorisation and complementarity targets that move the products of a longer trial step
  // towards target_mu. Returns the step length of the direction kept (alpha: the current one).
  double centrality_correctors(const Problem& qp, const Iterate& it, double mu, double target_mu,
                               double alpha, bool refine_step);
  // f(live, saved) for each part of the direction and of its complementarity targets rc1_, rc2_
  // (the copy kept while a corrector is tried).
  template <class F>
  void for_each_direction_part(int N, F&& f);
  void save_direction(int N) {
    for_each_direction_part(N, [](auto& live, auto& saved) { saved = live; });
  }
  void restore_direction(int N) {
    for_each_direction_part(N, [](auto& live, auto& saved) { live = saved; });
  }
  // Whether every complementarity product of it + alpha * step is at least kMinCentrality times
  // their mean.
  bool centred_after(const Iterate& it, double alpha) const;
  bool infeasibility_certificate(const Problem& qp, const Iterate& it, double rel_tol) const;
  void write_solution(const Problem& qp, const Iterate& it, Solution& sol) const;

  static double value(const Iterate& it, int k, int var) {
    return var < NU ? it.u[k](var) : it.x[k](var - NU);
  }

  // Compact inequality list, stage-ordered: stage k holds [begin_[k], begin_[k+1]).
  // var < NU indexes u_k, var >= NU indexes x_k(var - NU).
  int n_ = 0;       // horizon of the last solve
  int m_ = 0;       // number of inequalities
  int m_soft_ = 0;  // number of soft inequalities (each adds one complementarity pair)
  std::array<int, NMAX + 2> begin_{};
  std::array<int, kMaxIneq> var_{};
  std::array<double, kMaxIneq> sign_{}, bound_{}, z_{}, Z_{};
  std::array<bool, kMaxIneq> soft_{};

  std::array<Iterate, 3> iterates_{};

  // Residuals of the current iterate.
  std::array<VecX, NMAX + 1> rq_{};           // stationarity in x_k (k >= 1)
  std::array<VecU, NMAX> rr_{};               // stationarity in u_k
  std::array<VecX, NMAX> rb_{};               // dynamics
  std::array<double, kMaxIneq> rp_{}, rs_{};  // inequality, soft-slack stationarity
  double cost_gradient_inf_ = 0;              // |cost gradient|_inf at the current iterate
  double max_complementarity_ = 0;
  double stationarity_scale_ = 1;  // max(1, |cost gradient|_inf)
  double refine_skip_below_ = 0;   // refine() skips its correction below this residual
  static constexpr double kRefineSkipFactor = 1e-3;  // ... = this * the tightest tolerance

  // Newton system: diagonal weights, complementarity targets, effective gradients.
  std::array<double, kMaxIneq> w_{}, w1_{}, w2_{}, rc1_{}, rc2_{}, g1_{}, g2_{};
  std::array<double, kMaxIneq> inv_t_{}, inv_s_{}, inv_w12_{};  // 1/t, 1/s, 1/(w1 + w2)
  std::array<VecX, NMAX + 1> dq_diag_{}, gq_{};
  std::array<VecU, NMAX> du_diag_{}, gr_{};

  // Riccati factors.
  std::array<MatXX, NMAX + 1> P_{};
  std::array<VecX, NMAX + 1> p_{};
  std::array<MatUU, NMAX> L_{};   // Cholesky factor of Ru (lower triangle)
  std::array<MatXU, NMAX> Yt_{};  // Y' = Su' Lu^-T
  std::array<MatXU, NMAX> St_{};  // S_k' (copied once per solve)
  // Sparsity of A_k (fixed during a solve): column j has a_count_[k][j] nonzeros, in the rows
  // a_rows_[k][j * NX + 0 ..]. Products with A skip its exact zeros (dense A just costs more).
  std::array<std::array<std::uint8_t, NX * NX>, NMAX> a_rows_{};
  std::array<std::array<std::uint8_t, NX>, NMAX> a_count_{};
  static_assert(NX <= 255, "row indices of A are stored as uint8");
  std::array<VecU, NMAX> l_{};

  // Iterative refinement: residual of the Newton system and its correction.
  std::array<VecX, NMAX + 1> ex_{}, cx_{};
  std::array<VecU, NMAX> eu_{}, cu_{};
  std::array<VecX, NMAX> eb_{}, cpi_{};

  // Search direction (and the affine ineq. direction kept for the corrector).
  std::array<VecX, NMAX + 1> dx_{};
  std::array<VecU, NMAX> du_{};
  std::array<VecX, NMAX> dpi_{};
  std::array<double, kMaxIneq> dt_{}, dlam_{}, ds_{}, dnu_{};
  // Saved copy of the above and of rc1_, rc2_ (for_each_direction_part()).
  std::array<VecX, NMAX + 1> saved_dx_{};
  std::array<VecU, NMAX> saved_du_{};
  std::array<VecX, NMAX> saved_dpi_{};
  std::array<double, kMaxIneq> saved_dt_{}, saved_dlam_{}, saved_ds_{}, saved_dnu_{};
  std::array<double, kMaxIneq> saved_rc1_{}, saved_rc2_{};

  int current_ = 0;  // index into iterates_ of the last iterate (for bound_multipliers)

  // Dual warm start: multipliers of the last usable solve and the bound layout they belong to.
  void save_dual_warm_start(const Iterate& it);
  bool dual_warm_start_matches() const;
  int ws_m_ = -1;  // -1: nothing saved
  std::array<int, NMAX + 2> ws_begin_{};
  std::array<int, kMaxIneq> ws_var_{};
  std::array<double, kMaxIneq> ws_sign_{}, ws_lam_{}, ws_nu_{};
  bool ws_used_ = false;  // the last solve started from the saved multipliers
};

// ------------------------------------------------------------------------------------------

namespace detail {
// Every coefficient finite. A NaN or an infinity makes the sum NaN or infinite, so a finite sum
// proves it with one vectorised reduction; only a sum that overflowed (or a real NaN) needs the
// coefficient-wise check.
template <class M>
bool all_finite(const M& m) {
  return std::isfinite(m.sum()) || m.allFinite();
}
}  // namespace detail

template <int NX, int NU, int NMAX>
bool RiccatiIpm<NX, NU, NMAX>::validate(const Problem& qp) {
  using detail::all_finite;
  if (qp.N < 1 || qp.N > NMAX) return false;
  if (!all_finite(qp.x0)) return false;
  const int N = qp.N;
  for (int k = 0; k < N; ++k) {
    if (!all_finite(qp.A[k]) || !all_finite(qp.B[k]) || !all_finite(qp.b[k]) ||
        !all_finite(qp.S[k]) || !all_finite(qp.R[k]) || !all_finite(qp.r[k])) {
      return false;
    }
    for (int i = 0; i < NU; ++i) {
      const double lb = qp.lbu[k](i), ub = qp.ubu[k](i);
      // NaN fails every comparison below; +inf lower / -inf upper bounds cannot be met.
      if (!(lb <= ub) || !(lb < std::numeric_limits<double>::infinity()) ||
          !(ub > -std::numeric_limits<double>::infinity())) {
        return false;
      }
    }
  }
  for (int k = 0; k <= N; ++k) {
    if (!all_finite(qp.Q[k]) || !all_finite(qp.q[k])) return false;
    if (k == 0) continue;
    for (int i = 0; i < NX; ++i) {
      const double lb = qp.lbx[k](i), ub = qp.ubx[k](i);
      if (std::isnan(lb) || std::isnan(ub)) return false;
      if (!(lb < std::numeric_limits<double>::infinity()) ||
          !(ub > -std::numeric_limits<double>::infinity())) {
        return false;
      }
      if (qp.soft_x[k](i)) {
        const double w[4] = {qp.zl[k](i), qp.zu[k](i), qp.Zl[k](i), qp.Zu[k](i)};
        for (double v : w) {
          if (!(v >= 0.0) || !std::isfinite(v)) return false;
        }
      } else if (!(lb <= ub)) {
        return false;
      }
    }
  }
  return true;
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::build_inequalities(const Problem& qp) {
  int j = 0;
  int soft = 0;
  auto add = [&](int var, double sgn, double bnd, bool is_soft, double z, double Z) {
    var_[j] = var;
    sign_[j] = sgn;
    bound_[j] = bnd;
    soft_[j] = is_soft;
    z_[j] = z;
    Z_[j] = Z;
    soft += is_soft ? 1 : 0;
    ++j;
  };
  for (int k = 0; k <= qp.N; ++k) {
    begin_[k] = j;
    if (k < qp.N) {
      for (int i = 0; i < NU; ++i) {
        if (std::isfinite(qp.lbu[k](i))) add(i, 1.0, qp.lbu[k](i), false, 0.0, 0.0);
        if (std::isfinite(qp.ubu[k](i))) add(i, -1.0, qp.ubu[k](i), false, 0.0, 0.0);
      }
    }
    if (k >= 1) {
      for (int i = 0; i < NX; ++i) {
        const bool sft = qp.soft_x[k](i);
        if (std::isfinite(qp.lbx[k](i))) {
          add(NU + i, 1.0, qp.lbx[k](i), sft, qp.zl[k](i), qp.Zl[k](i));
        }
        if (std::isfinite(qp.ubx[k](i))) {
          add(NU + i, -1.0, qp.ubx[k](i), sft, qp.zu[k](i), qp.Zu[k](i));
        }
      }
    }
  }
  begin_[qp.N + 1] = j;
  n_ = qp.N;
  m_ = j;
  m_soft_ = soft;
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::initialize(const Problem& qp, const Solution& sol, bool warm,
                                          double mu_ws, Iterate& it) {
  ws_used_ = false;
  const int N = qp.N;
  bool use_warm = warm;
  if (use_warm) {
    // Reject a non-finite guess (fall back to the cold start).
    for (int k = 0; k <= N && use_warm; ++k) {
      use_warm = sol.x[k].allFinite() && sol.sl[k].allFinite() && sol.su[k].allFinite();
      if (k < N) use_warm = use_warm && sol.u[k].allFinite();
    }
  }
  it.x[0] = qp.x0;
  if (use_warm) {
    for (int k = 0; k < N; ++k) {
      it.u[k] = sol.u[k];
      it.x[k + 1] = sol.x[k + 1];
    }
  } else {
    // Inputs at the point of their box nearest to zero, states simulated: dynamics hold.
    for (int k = 0; k < N; ++k) {
      it.u[k] = VecU::Zero().cwiseMax(qp.lbu[k]).cwiseMin(qp.ubu[k]);
      it.x[k + 1] = qp.b[k];
      it.x[k + 1].noalias() += qp.A[k] * it.x[k];
      it.x[k + 1].noalias() += qp.B[k] * it.u[k];
    }
  }
  for (int k = 0; k < N; ++k) it.pi[k].setZero();
  for (int k = 0; k <= N; ++k) {
    for (int j = begin_[k]; j < begin_[k + 1]; ++j) {
      const double r = sign_[j] * (value(it, k, var_[j]) - bound_[j]);
      if (soft_[j]) {
        double s0 = kInitSlack + std::max(0.0, -r);
        if (use_warm && var_[j] >= NU) {
          const int i = var_[j] - NU;
          const double guess = sign_[j] > 0 ? sol.sl[k](i) : sol.su[k](i);
          s0 = std::max(s0 - kInitSlack + std::max(guess, 0.0), kInitSlack);
        }
        it.s[j] = s0;
        it.t[j] = std::max(r + s0, kInitSlack);
        it.nu[j] = slack_multiplier(j, s0, 1.0);
      } else {
        it.s[j] = 0.0;
        it.nu[j] = 0.0;
        it.t[j] = std::max(r, kInitSlack);
      }
      it.lam[j] = 1.0;
    }
  }
  if (!(mu_ws > 0.0) || !dual_warm_start_matches()) return;
  // Lift each pair to t*lam >= mu_ws: slacks to at least sqrt(mu_ws) (a point deep in the
  // interior is not needed, the multipliers carry the active set), multipliers to mu_ws / t.
  const double t_min = std::sqrt(mu_ws);
  for (int k = 0; k <= N; ++k) {
    for (int j = begin_[k]; j < begin_[k + 1]; ++j) {
      const double r = sign_[j] * (value(it, k, var_[j]) - bound_[j]);
      if (soft_[j]) {
        const double s0 = std::max(it.s[j] - kInitSlack, 0.0);
        it.s[j] = std::max(s0, t_min);
        it.nu[j] = std::max(ws_nu_[j], mu_ws / it.s[j]);
        it.t[j] = std::max(r + it.s[j], t_min);
      } else {
        it.t[j] = std::max(r, t_min);
      }
      it.lam[j] = std::max(ws_lam_[j], mu_ws / it.t[j]);
    }
  }
  ws_used_ = true;
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::scale_cold_multipliers(Iterate& it) const {
  const double scale = cost_gradient_inf_;
  for (int j = 0; j < m_; ++j) {
    it.lam[j] = std::max(it.lam[j], scale / it.t[j]);
    if (soft_[j]) it.nu[j] = slack_multiplier(j, it.s[j], it.lam[j]);
  }
}

template <int NX, int NU, int NMAX>
bool RiccatiIpm<NX, NU, NMAX>::dual_warm_start_matches() const {
  if (ws_m_ != m_) return false;
  for (int k = 0; k <= n_ + 1; ++k) {
    if (ws_begin_[k] != begin_[k]) return false;
  }
  for (int j = 0; j < m_; ++j) {
    if (ws_var_[j] != var_[j] || ws_sign_[j] != sign_[j]) return false;
  }
  return true;
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::shift_dual_warm_start(int stages) {
  if (ws_m_ < 0 || stages <= 0) return;
  const int N = n_;
  const auto same_layout = [this](int a, int b) {
    const int na = ws_begin_[a + 1] - ws_begin_[a];
    if (na != ws_begin_[b + 1] - ws_begin_[b]) return false;
    for (int i = 0; i < na; ++i) {
      if (ws_var_[ws_begin_[a] + i] != ws_var_[ws_begin_[b] + i] ||
          ws_sign_[ws_begin_[a] + i] != ws_sign_[ws_begin_[b] + i]) {
        return false;
      }
    }
    return true;
  };
  // Ascending k: stage k + stages is read before it is overwritten.
  for (int k = 0; k + stages <= N; ++k) {
    const int from = k + stages;
    if (!same_layout(k, from)) continue;
    for (int i = 0; i < ws_begin_[k + 1] - ws_begin_[k]; ++i) {
      ws_lam_[ws_begin_[k] + i] = ws_lam_[ws_begin_[from] + i];
      ws_nu_[ws_begin_[k] + i] = ws_nu_[ws_begin_[from] + i];
    }
  }
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::save_dual_warm_start(const Iterate& it) {
  ws_m_ = m_;
  ws_begin_ = begin_;
  for (int j = 0; j < m_; ++j) {
    ws_var_[j] = var_[j];
    ws_sign_[j] = sign_[j];
    ws_lam_[j] = it.lam[j];
    ws_nu_[j] = soft_[j] ? it.nu[j] : 0.0;
  }
}

template <int NX, int NU, int NMAX>
typename RiccatiIpm<NX, NU, NMAX>::Residuals RiccatiIpm<NX, NU, NMAX>::compute_residuals(
    const Problem& qp, const Iterate& it) {
  const int N = qp.N;
  Residuals res;
  double grad_inf = 0.0;
  double comp = 0.0;
  double comp_max = 0.0;
  for (int k = 0; k <= N; ++k) {
    if (k < N) {
      rr_[k] = qp.r[k];
      detail::add_mv<NU, NU>(qp.R[k], it.u[k], rr_[k]);
      detail::add_mv<NU, NX>(qp.S[k], it.x[k], rr_[k]);
      grad_inf = std::max(grad_inf, rr_[k].template lpNorm<Eigen::Infinity>());
      detail::add_mtv<NX, NU>(qp.B[k], it.pi[k], rr_[k]);
      rb_[k] = qp.b[k] - it.x[k + 1];
      detail::add_mv<NX, NX>(qp.A[k], it.x[k], rb_[k]);
      detail::add_mv<NX, NU>(qp.B[k], it.u[k], rb_[k]);
      res.equality =
          std::max(res.equality, rb_[k].cwiseAbs().template maxCoeff<Eigen::PropagateNaN>());
    }
    if (k >= 1) {
      rq_[k] = qp.q[k];
      detail::add_mv<NX, NX>(qp.Q[k], it.x[k], rq_[k]);
      if (k < N) detail::add_mtv<NU, NX>(qp.S[k], it.u[k], rq_[k]);
      grad_inf = std::max(grad_inf, rq_[k].template lpNorm<Eigen::Infinity>());
      rq_[k] -= it.pi[k - 1];
      if (k < N) detail::add_mtv<NX, NX>(qp.A[k], it.pi[k], rq_[k]);
    }
    for (int j = begin_[k]; j < begin_[k + 1]; ++j) {
      const int var = var_[j];
      const double v = value(it, k, var);
      double rp = sign_[j] * (v - bound_[j]) - it.t[j];
      if (soft_[j]) {
        rp += it.s[j];
        rs_[j] = z_[j] + Z_[j] * it.s[j] - it.lam[j] - it.nu[j];
        res.stationarity = std::max(res.stationarity, std::abs(rs_[j]));
        comp += it.s[j] * it.nu[j];
        comp_max = std::max(comp_max, it.s[j] * it.nu[j]);
      }
      rp_[j] = rp;
      res.inequality = std::max(res.inequality, std::abs(rp));
      comp += it.t[j] * it.lam[j];
      comp_max = std::max(comp_max, it.t[j] * it.lam[j]);
      if (var < NU) {
        rr_[k](var) -= sign_[j] * it.lam[j];
      } else {
        rq_[k](var - NU) -= sign_[j] * it.lam[j];
      }
    }
  }
  double fin = comp + res.inequality + res.equality + res.stationarity;
  for (int k = 0; k <= N; ++k) {
    if (k < N) {
      const double a = rr_[k].cwiseAbs().template maxCoeff<Eigen::PropagateNaN>();
      res.stationarity = std::max(res.stationarity, a);
      fin += a;
    }
    if (k >= 1) {
      const double a = rq_[k].cwiseAbs().template maxCoeff<Eigen::PropagateNaN>();
      res.stationarity = std::max(res.stationarity, a);
      fin += a;
    }
  }
  const int pairs = m_ + m_soft_;
  res.mu = pairs > 0 ? comp / pairs : 0.0;
  res.complementarity = comp_max;
  max_complementarity_ = comp_max;
  res.finite = std::isfinite(fin);
  cost_gradient_inf_ = grad_inf;
  stationarity_scale_ = std::max(1.0, grad_inf);
  return res;
}

template <int NX, int NU, int NMAX>
bool RiccatiIpm<NX, NU, NMAX>::factorize(const Problem& qp, const Iterate& it) {
  const int N = qp.N;
  for (int k = 0; k <= N; ++k) {
    dq_diag_[k].setZero();
    if (k < N) du_diag_[k].setZero();
    for (int j = begin_[k]; j < begin_[k + 1]; ++j) {
      double w;
      if (soft_[j]) {
        inv_t_[j] = 1.0 / it.t[j];
        inv_s_[j] = 1.0 / it.s[j];
        const double w1 = it.lam[j] * inv_t_[j];
        const double w2 = Z_[j] + it.nu[j] * inv_s_[j];
        w1_[j] = w1;
        w2_[j] = w2;
        inv_w12_[j] = 1.0 / (w1 + w2);
        w = w1 * w2 * inv_w12_[j];
      } else {
        inv_t_[j] = 1.0 / it.t[j];
        w = it.lam[j] * inv_t_[j];
      }
      w_[j] = w;
      if (var_[j] < NU) {
        du_diag_[k](var_[j]) += w;
      } else {
        dq_diag_[k](var_[j] - NU) += w;
      }
    }
  }
  P_[N] = qp.Q[N];
  P_[N].diagonal() += dq_diag_[N];
  MatXX PA, PAt, APA;
  MatXU PB;
  MatUU Ru;
  for (int k = N - 1; k >= 0; --k) {
    const MatXX& P = P_[k + 1];
    const MatXU& B = qp.B[k];
    for (int j = 0; j < NU; ++j) {
      VecX c = VecX::Zero();
      for (int l = 0; l < NX; ++l) detail::axpy<NX>(c, P.col(l), B(l, j));
      detail::assign<NX>(PB.col(j), c);
    }
    Ru = qp.R[k];
    Ru.diagonal() += du_diag_[k];
    for (int j = 0; j < NU; ++j) {
      for (int i = j; i < NU; ++i) Ru(i, j) += detail::dot<NX>(B.col(i), PB.col(j));
    }
    MatUU& L = L_[k];
    L = Ru;
    if (!detail::cholesky_in_place<NU>(L)) {
      // Rounding can make Ru slightly indefinite once the bound weights are huge (mu -> 0):
      // one retry with a tiny relative regularisation before giving up.
      L = Ru;
      L.diagonal().array() += 1e-9 * std::max(1.0, Ru.diagonal().cwiseAbs().maxCoeff());
      if (!detail::cholesky_in_place<NU>(L)) return false;
    }
    if (k >= 1) {
      mul_a(k, P, qp.A[k], PA);
      PAt = PA.transpose();
    }
    // Su' = S' + A' P B (= (PA)' B where PA is needed anyway: axpys instead of dot products),
    // then Y' = Su' L^-T column by column.
    MatXU& Yt = Yt_[k];
    for (int j = 0; j < NU; ++j) {
      VecX c;
      detail::assign<NX>(c, St_[k].col(j));
      if (k >= 1) {
        for (int l = 0; l < NX; ++l) detail::axpy<NX>(c, PAt.col(l), B(l, j));
      } else {
        detail::add_mtv<NX, NX>(qp.A[k], PB.col(j), c);
      }
      for (int l = 0; l < j; ++l) detail::axpy<NX>(c, Yt.col(l), -L(j, l));
      const double inv = 1.0 / L(j, j);
      VecX y = VecX::Zero();
      detail::axpy<NX>(y, c, inv);
      detail::assign<NX>(Yt.col(j), y);
    }
    if (k >= 1) {
      // P_k = Q~ + A'PA - Y'Y with A'PA = (PA)' A (P is symmetric).
      mul_a(k, PAt, qp.A[k], APA);
      MatXX& Pk = P_[k];
      for (int j = 0; j < NX; ++j) {
        VecX c;
        detail::assign<NX>(c, APA.col(j));
        detail::axpy<NX>(c, qp.Q[k].col(j), 1.0);
        for (int l = 0; l < NU; ++l) detail::axpy<NX>(c, Yt.col(l), -Yt(j, l));
        detail::assign<NX>(Pk.col(j), c);
        Pk(j, j) += dq_diag_[k](j);  // after the store: c stays in registers
      }
    }
  }
  // A non-finite value anywhere propagates into the stage-0 factors (or P_1).
  return Yt_[0].allFinite() && L_[0].allFinite() && (N < 2 || P_[1].allFinite());
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::analyse_sparsity(const Problem& qp) {
  for (int k = 0; k < qp.N; ++k) {
    for (int j = 0; j < NX; ++j) {
      int c = 0;
      for (int i = 0; i < NX; ++i) {
        if (qp.A[k](i, j) != 0.0) a_rows_[k][j * NX + c++] = static_cast<std::uint8_t>(i);
      }
      a_count_[k][j] = static_cast<std::uint8_t>(c);
    }
    St_[k] = qp.S[k].transpose();
  }
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::mul_a(int k, const MatXX& X, const MatXX& A, MatXX& out) const {
  for (int j = 0; j < NX; ++j) {
    VecX c = VecX::Zero();
    const std::uint8_t* rows = &a_rows_[k][j * NX];
    const int n = a_count_[k][j];
    for (int l = 0; l < n; ++l) detail::axpy<NX>(c, X.col(rows[l]), A(rows[l], j));
    detail::assign<NX>(out.col(j), c);
  }
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::riccati_solve(
    int N, const Problem& qp, const std::array<VecX, NMAX + 1>& gq,
    const std::array<VecU, NMAX>& gr, const std::array<VecX, NMAX>& rb,
    std::array<VecX, NMAX + 1>& dx, std::array<VecU, NMAX>& du, std::array<VecX, NMAX>& dpi) {
  // Backward vector recursion with the stored factors.
  p_[N] = gq[N];
  VecX h;
  VecU gu;
  for (int k = N - 1; k >= 0; --k) {
    detail::assign<NX>(h, p_[k + 1]);
    detail::add_mv<NX, NX>(P_[k + 1], rb[k], h);
    gu = gr[k];
    detail::add_mtv<NX, NU>(qp.B[k], h, gu);
    detail::solve_lower<NU>(L_[k], gu);
    l_[k] = gu;
    if (k >= 1) {
      VecX pk;
      detail::assign<NX>(pk, gq[k]);
      detail::add_mtv<NX, NX>(qp.A[k], h, pk);
      detail::sub_mv<NX, NU>(Yt_[k], l_[k], pk);
      detail::assign<NX>(p_[k], pk);
    }
  }
  // Forward: du = -Lu^-T (Y dx + l), dx+ = A dx + B du + rb, dpi = P+ dx+ + p+.
  dx[0].setZero();
  VecU tmp;
  for (int k = 0; k < N; ++k) {
    tmp = l_[k];
    detail::add_mtv<NX, NU>(Yt_[k], dx[k], tmp);
    detail::solve_lower_transposed<NU>(L_[k], tmp);
    du[k] = -tmp;
    VecX xn;
    detail::assign<NX>(xn, rb[k]);
    detail::add_mv<NX, NX>(qp.A[k], dx[k], xn);
    detail::add_mv<NX, NU>(qp.B[k], du[k], xn);
    detail::assign<NX>(dx[k + 1], xn);
    VecX d;
    detail::assign<NX>(d, p_[k + 1]);
    detail::add_mv<NX, NX>(P_[k + 1], xn, d);
    detail::assign<NX>(dpi[k], d);
  }
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::refine(const Problem& qp) {
  // Residual of the condensed Newton system at the computed direction, then one correction
  // with the same factors (the diagonal weights grow like 1/mu: this keeps steps accurate).
  const int N = qp.N;
  for (int k = 0; k <= N; ++k) {
    if (k < N) {
      eu_[k] = gr_[k] + du_diag_[k].cwiseProduct(du_[k]);
      detail::add_mv<NU, NU>(qp.R[k], du_[k], eu_[k]);
      if (k >= 1) detail::add_mv<NU, NX>(qp.S[k], dx_[k], eu_[k]);
      detail::add_mtv<NX, NU>(qp.B[k], dpi_[k], eu_[k]);
      eb_[k] = rb_[k] - dx_[k + 1];
      detail::add_mv<NX, NU>(qp.B[k], du_[k], eb_[k]);
      if (k >= 1) detail::add_mv<NX, NX>(qp.A[k], dx_[k], eb_[k]);
    }
    if (k >= 1) {
      ex_[k] = gq_[k] + dq_diag_[k].cwiseProduct(dx_[k]) - dpi_[k - 1];
      detail::add_mv<NX, NX>(qp.Q[k], dx_[k], ex_[k]);
      if (k < N) {
        detail::add_mtv<NU, NX>(qp.S[k], du_[k], ex_[k]);
        detail::add_mtv<NX, NX>(qp.A[k], dpi_[k], ex_[k]);
      }
    }
  }
  // The correction is skipped when the residual is far below the termination tolerances: it
  // could not change a step's effect on the KKT residuals measurably. (A NaN residual means a
  // NaN direction, which the finiteness checks after the step report either way.)
  double e_inf = 0.0;
  for (int k = 0; k <= N; ++k) {
    if (k < N) {
      e_inf = std::max(e_inf, eu_[k].cwiseAbs().template maxCoeff<Eigen::PropagateNaN>());
      e_inf = std::max(e_inf, eb_[k].cwiseAbs().template maxCoeff<Eigen::PropagateNaN>());
    }
    if (k >= 1) e_inf = std::max(e_inf, ex_[k].cwiseAbs().template maxCoeff<Eigen::PropagateNaN>());
  }
  if (e_inf <= refine_skip_below_) return;
  riccati_solve(N, qp, ex_, eu_, eb_, cx_, cu_, cpi_);
  for (int k = 0; k < N; ++k) {
    du_[k] -= cu_[k];
    dx_[k + 1] -= cx_[k + 1];
    dpi_[k] -= cpi_[k];
  }
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::solve_newton(const Problem& qp, const Iterate& it,
                                            bool refine_step) {
  const int N = qp.N;
  // Effective gradients: residuals plus the eliminated inequality/slack terms.
  for (int k = 0; k <= N; ++k) {
    if (k >= 1) gq_[k] = rq_[k];
    if (k < N) gr_[k] = rr_[k];
    for (int j = begin_[k]; j < begin_[k + 1]; ++j) {
      const double g1 = (rc1_[j] + it.lam[j] * rp_[j]) * inv_t_[j];
      g1_[j] = g1;
      double g;
      if (soft_[j]) {
        const double g2 = rs_[j] + rc2_[j] * inv_s_[j];
        g2_[j] = g2;
        g = (g1 * w2_[j] - w1_[j] * g2) * inv_w12_[j];
      } else {
        g = g1;
      }
      if (var_[j] < NU) {
        gr_[k](var_[j]) += sign_[j] * g;
      } else {
        gq_[k](var_[j] - NU) += sign_[j] * g;
      }
    }
  }
  riccati_solve(N, qp, gq_, gr_, rb_, dx_, du_, dpi_);
  if (refine_step) refine(qp);
  // Recover the inequality directions.
  for (int k = 0; k <= N; ++k) {
    for (int j = begin_[k]; j < begin_[k + 1]; ++j) {
      const int var = var_[j];
      const double dv = sign_[j] * (var < NU ? du_[k](var) : dx_[k](var - NU));
      double dsj = 0.0;
      if (soft_[j]) {
        dsj = -(g2_[j] + g1_[j] + w1_[j] * dv) * inv_w12_[j];
        dnu_[j] = -(rc2_[j] + it.nu[j] * dsj) * inv_s_[j];
      } else {
        dnu_[j] = 0.0;
      }
      ds_[j] = dsj;
      dt_[j] = dv + dsj + rp_[j];
      dlam_[j] = -(rc1_[j] + it.lam[j] * dt_[j]) * inv_t_[j];
    }
  }
}

template <int NX, int NU, int NMAX>
double RiccatiIpm<NX, NU, NMAX>::max_step(const Iterate& it, double cap) const {
  double a = cap;
  for (int j = 0; j < m_; ++j) {
    // v + a d >= 0 limits a only where d < 0; the division is done only when it can lower a
    // (v < -a d). ds = dnu = 0 for hard bounds (set by solve_newton): no test of soft_ needed.
    if (dt_[j] < 0.0 && it.t[j] < -a * dt_[j]) a = std::min(a, -it.t[j] / dt_[j]);
    if (dlam_[j] < 0.0 && it.lam[j] < -a * dlam_[j]) a = std::min(a, -it.lam[j] / dlam_[j]);
    if (ds_[j] < 0.0 && it.s[j] < -a * ds_[j]) a = std::min(a, -it.s[j] / ds_[j]);
    if (dnu_[j] < 0.0 && it.nu[j] < -a * dnu_[j]) a = std::min(a, -it.nu[j] / dnu_[j]);
  }
  return a;
}

template <int NX, int NU, int NMAX>
double RiccatiIpm<NX, NU, NMAX>::step_length(const Iterate& it, double mu) const {
  // Fraction to boundary tau = max(0.995, 1 - mu): 0.995 far from the solution, tending to 1 as
  // the complementarity vanishes, so that the last iterations are not each cut to 99.5 % of
  // their progress (which caps the reduction of mu at a factor of 200 per iteration). A step
  // that stays feasible up to 1 / tau is taken whole. The longer step is kept only if it leaves
  // every pair near the central path; a pair driven to zero ahead of the others would make the
  // next Newton systems ill-conditioned (seen on the recorded gust QP at mu ~ 1e-14).
  const double safe = std::min(1.0, kStepToBoundary * max_step(it));
  const double tau = 1.0 - mu;
  if (!(tau > kStepToBoundary)) return safe;
  const double alpha = std::min(1.0, tau * max_step(it, 1.0 / tau));
  if (alpha <= safe) return safe;
  return centred_after(it, alpha) ? alpha : safe;
}

template <int NX, int NU, int NMAX>
double RiccatiIpm<NX, NU, NMAX>::centrality_correctors(const Problem& qp, const Iterate& it,
                                                       double mu, double target_mu, double alpha,
                                                       bool refine_step) {
  const double low = kCorrectorLow * target_mu;
  const double high = kCorrectorHigh * target_mu;
  // Wanted change of a product v at the trial step: up to low, down to high (by at most high:
  // large products are left to the barrier, the outliers below are what shortens the step).
  const auto correction = [low, high](double v) {
    if (v < low) return low - v;
    if (v > high) return std::max(high - v, -high);
    return 0.0;
  };
  for (int c = 0; c < kMaxCorrectors && alpha < kCorrectBelowStep; ++c) {
    const double trial = std::min(1.0, kCorrectorStepGain * alpha);
    save_direction(qp.N);
    // lam dt + t dlam = -rc1 (solve_newton): lowering rc1 by c raises the product by c.
    for (int j = 0; j < m_; ++j) {
      rc1_[j] -= correction((it.t[j] + trial * dt_[j]) * (it.lam[j] + trial * dlam_[j]));
      if (soft_[j]) {
        rc2_[j] -= correction((it.s[j] + trial * ds_[j]) * (it.nu[j] + trial * dnu_[j]));
      }
    }
    solve_newton(qp, it, refine_step);
    const double a = step_length(it, mu);
    if (!(a >= alpha + kCorrectorAcceptance * (trial - alpha))) {
      restore_direction(qp.N);
      break;
    }
    alpha = a;
  }
  return alpha;
}

template <int NX, int NU, int NMAX>
template <class F>
void RiccatiIpm<NX, NU, NMAX>::for_each_direction_part(int N, F&& f) {
  for (int k = 0; k < N; ++k) {
    f(dx_[k + 1], saved_dx_[k + 1]);
    f(du_[k], saved_du_[k]);
    f(dpi_[k], saved_dpi_[k]);
  }
  for (int j = 0; j < m_; ++j) {
    f(dt_[j], saved_dt_[j]);
    f(dlam_[j], saved_dlam_[j]);
    f(ds_[j], saved_ds_[j]);
    f(dnu_[j], saved_dnu_[j]);
    f(rc1_[j], saved_rc1_[j]);
    f(rc2_[j], saved_rc2_[j]);
  }
}

template <int NX, int NU, int NMAX>
bool RiccatiIpm<NX, NU, NMAX>::centred_after(const Iterate& it, double alpha) const {
  double min_product = std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (int j = 0; j < m_; ++j) {
    const double p = (it.t[j] + alpha * dt_[j]) * (it.lam[j] + alpha * dlam_[j]);
    min_product = std::min(min_product, p);
    sum += p;
    if (soft_[j]) {
      const double q = (it.s[j] + alpha * ds_[j]) * (it.nu[j] + alpha * dnu_[j]);
      min_product = std::min(min_product, q);
      sum += q;
    }
  }
  return min_product >= kMinCentrality * sum / (m_ + m_soft_);
}

template <int NX, int NU, int NMAX>
bool RiccatiIpm<NX, NU, NMAX>::infeasibility_certificate(const Problem& qp, const Iterate& it,
                                                         double rel_tol) const {
  const int N = qp.N;
  double lam_max = 0.0;
  for (int j = 0; j < m_; ++j) {
    if (!soft_[j]) lam_max = std::max(lam_max, it.lam[j]);
  }
  if (!(lam_max > 1e4 * (1.0 + cost_gradient_inf_))) return false;
  // Farkas: c = gradient of the multiplier terms of the Lagrangian (cost left out, soft
  // multipliers left out: they are zero in any certificate), g = its constant part.
  double c_inf = 0.0;
  double g = 0.0;
  VecU cu;
  VecX cx;
  for (int k = 0; k <= N; ++k) {
    if (k < N) {
      cu.noalias() = qp.B[k].transpose() * it.pi[k];
      g += it.pi[k].dot(qp.b[k]);
    }
    if (k == 0) g += it.pi[0].dot(qp.A[0] * qp.x0);
    if (k >= 1) {
      cx = -it.pi[k - 1];
      if (k < N) cx.noalias() += qp.A[k].transpose() * it.pi[k];
    }
    for (int j = begin_[k]; j < begin_[k + 1]; ++j) {
      if (soft_[j]) continue;
      g += it.lam[j] * sign_[j] * bound_[j];
      if (var_[j] < NU) {
        cu(var_[j]) -= sign_[j] * it.lam[j];
      } else {
        cx(var_[j] - NU) -= sign_[j] * it.lam[j];
      }
    }
    if (k < N) c_inf = std::max(c_inf, cu.template lpNorm<Eigen::Infinity>());
    if (k >= 1) c_inf = std::max(c_inf, cx.template lpNorm<Eigen::Infinity>());
  }
  return g > 0.0 && c_inf <= rel_tol * g;
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::write_solution(const Problem& qp, const Iterate& it,
                                              Solution& sol) const {
  const int N = qp.N;
  for (int k = 0; k <= N; ++k) {
    sol.x[k] = it.x[k];
    sol.sl[k].setZero();
    sol.su[k].setZero();
    if (k < N) {
      sol.u[k] = it.u[k];
      sol.pi[k] = it.pi[k];
    }
    for (int j = begin_[k]; j < begin_[k + 1]; ++j) {
      if (!soft_[j]) continue;
      const int i = var_[j] - NU;
      (sign_[j] > 0 ? sol.sl[k] : sol.su[k])(i) = it.s[j];
    }
  }
}

template <int NX, int NU, int NMAX>
void RiccatiIpm<NX, NU, NMAX>::bound_multipliers(std::array<VecU, NMAX>& lam_lbu,
                                                 std::array<VecU, NMAX>& lam_ubu,
                                                 std::array<VecX, NMAX + 1>& lam_lbx,
                                                 std::array<VecX, NMAX + 1>& lam_ubx) const {
  const Iterate& it = iterates_[current_];
  for (auto& v : lam_lbu) v.setZero();
  for (auto& v : lam_ubu) v.setZero();
  for (auto& v : lam_lbx) v.setZero();
  for (auto& v : lam_ubx) v.setZero();
  for (int k = 0; k <= n_; ++k) {
    for (int j = begin_[k]; j < begin_[k + 1]; ++j) {
      const int var = var_[j];
      if (var < NU) {
        (sign_[j] > 0 ? lam_lbu[k] : lam_ubu[k])(var) = it.lam[j];
      } else {
        (sign_[j] > 0 ? lam_lbx[k] : lam_ubx[k])(var - NU) = it.lam[j];
      }
    }
  }
}

template <int NX, int NU, int NMAX>
QpStatus RiccatiIpm<NX, NU, NMAX>::solve(const Problem& qp, Solution& sol,
                                         const IpmSettings& settings, IpmInfo* info) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto elapsed_us = [&start]() {
    return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  };
  IpmInfo local_info;
  IpmInfo& inf = info != nullptr ? *info : local_info;
  inf = IpmInfo{};
  ws_used_ = false;
  const auto finish = [&](QpStatus status) {
    inf.solve_time_us = elapsed_us();
    inf.dual_warm_started = ws_used_;
    // Multipliers of a failed solve are no guess for the next one.
    if (status != QpStatus::kSuccess && status != QpStatus::kMaxIterations &&
        status != QpStatus::kTimeBudget) {
      ws_m_ = -1;
    }
    return status;
  };
  if (!validate(qp)) return finish(QpStatus::kInvalidInput);

  build_inequalities(qp);
  analyse_sparsity(qp);
  refine_skip_below_ =
      kRefineSkipFactor * std::min(std::min(settings.tol_stationarity, settings.tol_equality),
                                   std::min(settings.tol_inequality, settings.tol_complementarity));
  int cur = 0;
  int best = 0;
  initialize(qp, sol, settings.warm_start, settings.warm_start_dual_mu, iterates_[cur]);
  Residuals res = compute_residuals(qp, iterates_[cur]);
  if (!ws_used_ && res.finite) {
    // The cost gradient of the initial point is known only now (compute_residuals).
    scale_cold_multipliers(iterates_[cur]);
    res = compute_residuals(qp, iterates_[cur]);
  }
  Residuals best_res = res;
  current_ = cur;
  if (!res.finite) return finish(QpStatus::kNumericalFailure);

  const auto record = [&](const Residuals& r) {
    inf.res_stationarity = r.stationarity;
    inf.res_equality = r.equality;
    inf.res_inequality = r.inequality;
    inf.res_complementarity = r.complementarity;
  };
  const auto converged = [&](const Residuals& r) {
    return r.stationarity <= settings.tol_stationarity * stationarity_scale_ &&
           r.equality <= settings.tol_equality && r.inequality <= settings.tol_inequality &&
           r.complementarity <= settings.tol_complementarity;
  };
  const auto primal_converged = [&](const Residuals& r) {
    return r.equality <= settings.tol_equality && r.inequality <= settings.tol_inequality;
  };
  const int pairs = m_ + m_soft_;

  while (true) {
    if (converged(res)) {
      write_solution(qp, iterates_[cur], sol);
      save_dual_warm_start(iterates_[cur]);
      record(res);
      return finish(QpStatus::kSuccess);
    }
    if (!primal_converged(res) && infeasibility_certificate(qp, iterates_[cur], 1e-6)) {
      record(res);
      return finish(QpStatus::kInfeasible);
    }
    if (inf.iterations >= settings.max_iterations) {
      if (!primal_converged(res) && infeasibility_certificate(qp, iterates_[cur], 1e-3)) {
        record(res);
        return finish(QpStatus::kInfeasible);
      }
      write_solution(qp, iterates_[best], sol);
      save_dual_warm_start(iterates_[best]);
      record(best_res);
      return finish(QpStatus::kMaxIterations);
    }
    if (settings.time_budget_us > 0.0 && inf.iterations > 0 &&
        elapsed_us() >= settings.time_budget_us) {
      write_solution(qp, iterates_[best], sol);
      save_dual_warm_start(iterates_[best]);
      record(best_res);
      return finish(QpStatus::kTimeBudget);
    }

    const Iterate& it = iterates_[cur];
    if (!factorize(qp, it)) return finish(QpStatus::kNumericalFailure);
    const double mu = res.mu;
    double alpha = 1.0;
    if (pairs > 0) {
      // Predictor (affine scaling).
      for (int j = 0; j < m_; ++j) {
        rc1_[j] = it.t[j] * it.lam[j];
        rc2_[j] = soft_[j] ? it.s[j] * it.nu[j] : 0.0;
      }
      solve_newton(qp, it, false);
      const double a_aff = max_step(it);
      double mu_aff = 0.0;
      for (int j = 0; j < m_; ++j) {
        mu_aff += (it.t[j] + a_aff * dt_[j]) * (it.lam[j] + a_aff * dlam_[j]);
        if (soft_[j]) mu_aff += (it.s[j] + a_aff * ds_[j]) * (it.nu[j] + a_aff * dnu_[j]);
      }
      mu_aff /= pairs;
      const double ratio = mu > 0.0 ? std::min(1.0, mu_aff / mu) : 0.0;
      const double sigma = ratio * ratio * ratio;
      // Centring target sigma mu, but not below kTargetFloor x the tolerance: products driven far
      // below what termination needs only raise the bound weights lam/t ~ 1/mu and with them the
      // rounding error of the multipliers' steps (on a degenerate bound of the MPC-sized test
      // problem the stationarity then grew with every iteration until the solve failed).
      const double target_mu = std::max(sigma * mu, kTargetFloor * settings.tol_complementarity);
      // Corrector: same factorisation, new complementarity targets.
      for (int j = 0; j < m_; ++j) {
        rc1_[j] = it.t[j] * it.lam[j] + dt_[j] * dlam_[j] - target_mu;
        rc2_[j] = soft_[j] ? it.s[j] * it.nu[j] + ds_[j] * dnu_[j] - target_mu : 0.0;
      }
      solve_newton(qp, it, mu < kRefineBelowMu);
      alpha =
          centrality_correctors(qp, it, mu, target_mu, step_length(it, mu), mu < kRefineBelowMu);
    } else {
      solve_newton(qp, it, true);
    }
    if (!std::isfinite(alpha)) return finish(QpStatus::kNumericalFailure);

    // Step into a buffer that is neither the current nor the best iterate.
    int next = 0;
    while (next == cur || next == best) ++next;
    Iterate& nx = iterates_[next];
    const int N = qp.N;
    nx.x[0] = it.x[0];
    for (int k = 0; k < N; ++k) {
      nx.u[k] = it.u[k] + alpha * du_[k];
      nx.x[k + 1] = it.x[k + 1] + alpha * dx_[k + 1];
      nx.pi[k] = it.pi[k] + alpha * dpi_[k];
    }
    for (int j = 0; j < m_; ++j) {
      nx.t[j] = it.t[j] + alpha * dt_[j];
      nx.lam[j] = it.lam[j] + alpha * dlam_[j];
      nx.s[j] = it.s[j] + alpha * ds_[j];
      nx.nu[j] = it.nu[j] + alpha * dnu_[j];
    }
    ++inf.iterations;
    res = compute_residuals(qp, nx);
    if (!res.finite) {
      // Keep the last finite iterate as the answer of a failed step.
      return finish(QpStatus::kNumericalFailure);
    }
    cur = next;
    current_ = cur;
    if (res.merit() <= best_res.merit()) {
      best = cur;
      best_res = res;
    }
  }
}

}  // namespace apflight::qp
