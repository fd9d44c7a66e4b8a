// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Optimal-control-structured QP (the problem the MPC hands to our interior-point solver).
//
//   minimise   sum_{k=0}^{N-1} [ 0.5 x_k' Q_k x_k + x_k' S_k' u_k + 0.5 u_k' R_k u_k + q_k' x_k +
//   r_k' u_k ]
//            + 0.5 x_N' Q_N x_N + q_N' x_N
//            + sum_k  slack penalties (below)
//   subject to x_0 = x0                                  (given: the current state estimate)
//              x_{k+1} = A_k x_k + B_k u_k + b_k,  k = 0..N-1
//              lbu_k <= u_k <= ubu_k                     (hard; +-inf allowed)
//              lbx_k - sl_k <= x_k <= ubx_k + su_k,  k = 1..N   (soft where soft_x_k(i) is true)
//              sl_k, su_k >= 0, cost  zl' sl + 0.5 sl' diag(Zl) sl  (same for the upper side)
//
// Bounds of +-infinity mean "no bound" and cost nothing in the solver. Dimensions are
// compile-time (fixed-size Eigen, no heap); the horizon N <= NMAX is chosen at run time.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>

namespace apflight::qp {

template <int NX, int NU, int NMAX>
struct OcpQp {
  static constexpr int kNx = NX;
  static constexpr int kNu = NU;
  static constexpr int kNmax = NMAX;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using MatXU = Eigen::Matrix<double, NX, NU>;
  using MatUX = Eigen::Matrix<double, NU, NX>;
  using MatUU = Eigen::Matrix<double, NU, NU>;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using MaskX = Eigen::Matrix<bool, NX, 1>;

  int N = NMAX;  // horizon length actually used, 1 <= N <= NMAX
  VecX x0 = VecX::Zero();

  // dynamics, k = 0..N-1
  std::array<MatXX, NMAX> A{};
  std::array<MatXU, NMAX> B{};
  std::array<VecX, NMAX> b{};

  // cost, k = 0..N (index N uses Q and q only)
  std::array<MatXX, NMAX + 1> Q{};
  std::array<MatUX, NMAX> S{};
  std::array<MatUU, NMAX> R{};
  std::array<VecX, NMAX + 1> q{};
  std::array<VecU, NMAX> r{};

  // bounds: input bounds for k = 0..N-1, state bounds for k = 1..N (index 0 unused)
  std::array<VecU, NMAX> lbu{};
  std::array<VecU, NMAX> ubu{};
  std::array<VecX, NMAX + 1> lbx{};
  std::array<VecX, NMAX + 1> ubx{};
  std::array<MaskX, NMAX + 1> soft_x{};   // true: that state bound is softened with slacks
  std::array<VecX, NMAX + 1> zl{}, zu{};  // L1 slack weights (>= 0)
  std::array<VecX, NMAX + 1> Zl{}, Zu{};  // L2 slack weights (> 0 where soft)

  // Reset to an unconstrained, zero problem of horizon n.
  void clear(int n) {
    N = n;
    x0.setZero();
    const double inf = std::numeric_limits<double>::infinity();
    for (int k = 0; k < NMAX; ++k) {
      A[k].setZero();
      B[k].setZero();
      b[k].setZero();
      S[k].setZero();
      R[k].setZero();
      r[k].setZero();
      lbu[k].setConstant(-inf);
      ubu[k].setConstant(inf);
    }
    for (int k = 0; k <= NMAX; ++k) {
      Q[k].setZero();
      q[k].setZero();
      lbx[k].setConstant(-inf);
      ubx[k].setConstant(inf);
      soft_x[k].setConstant(false);
      zl[k].setZero();
      zu[k].setZero();
      Zl[k].setZero();
      Zu[k].setZero();
    }
  }
};

// Primal-dual solution: states, inputs, the dynamics multipliers pi_k (k = 0..N-1) and slacks.
template <int NX, int NU, int NMAX>
struct OcpQpSolution {
  std::array<Eigen::Matrix<double, NX, 1>, NMAX + 1> x{};
  std::array<Eigen::Matrix<double, NU, 1>, NMAX> u{};
  std::array<Eigen::Matrix<double, NX, 1>, NMAX> pi{};
  std::array<Eigen::Matrix<double, NX, 1>, NMAX + 1> sl{}, su{};
};

enum class QpStatus : uint8_t {
  kSuccess = 0,
  kMaxIterations = 1,     // best iterate returned, finite, but tolerances not met
  kInfeasible = 2,        // hard bounds cannot be met (detected by the IPM)
  kNumericalFailure = 3,  // factorisation failed or a non-finite value appeared; solution untouched
  kTimeBudget = 4,        // stopped by the optional time budget; best finite iterate returned
  kInvalidInput = 5,      // non-finite data or inconsistent bounds (lb > ub) in the problem
};

inline const char* to_string(QpStatus s) {
  switch (s) {
    case QpStatus::kSuccess: return "success";
    case QpStatus::kMaxIterations: return "max_iterations";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kNumericalFailure: return "numerical_failure";
    case QpStatus::kTimeBudget: return "time_budget";
    case QpStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

}  // namespace apflight::qp
