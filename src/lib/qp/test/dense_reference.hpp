// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Test-only helpers: random OCP QPs and an independent dense reference solver.
//
// The reference stacks all variables z = [u_0, x_1, u_1, ..., x_N, soft slacks] into one
// dense QP  min 0.5 z'Hz + f'z  s.t.  E z = e,  G z >= h  and solves it with a plain
// (non-Mehrotra) primal-dual path-following method whose KKT systems are solved by a dynamic
// full-pivoting LU; soft slacks are explicit variables. No code is shared with the solver.
#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "qp/ocp_qp.hpp"

namespace apflight::qp::test {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct DenseQp {
  MatrixXd H, E, G;
  VectorXd f, e, h;
};

struct DenseResult {
  VectorXd z, y, lam;
  bool converged = false;
  int iterations = 0;
};

// Equality-constrained: one KKT solve. Inequality-constrained: dense primal-dual method with
// Mehrotra's centering heuristic on the full (unreduced in z) KKT system.
inline DenseResult solve_dense(const DenseQp& p, int max_iterations = 100) {
  const int n = static_cast<int>(p.H.rows());
  const int me = static_cast<int>(p.E.rows());
  const int mi = static_cast<int>(p.G.rows());
  DenseResult out;
  out.z = VectorXd::Zero(n);
  out.y = VectorXd::Zero(me);
  out.lam = VectorXd::Ones(mi);
  VectorXd w = VectorXd::Ones(mi);
  for (int it = 0; it < max_iterations; ++it) {
    const VectorXd rd = p.H * out.z + p.f - p.E.transpose() * out.y - p.G.transpose() * out.lam;
    const VectorXd re = p.E * out.z - p.e;
    const VectorXd ri = p.G * out.z - p.h - w;
    const double mu = mi > 0 ? w.dot(out.lam) / mi : 0.0;
    const double res = std::max({rd.lpNorm<Eigen::Infinity>(), re.lpNorm<Eigen::Infinity>(),
                                 mi > 0 ? ri.lpNorm<Eigen::Infinity>() : 0.0, mu});
    out.iterations = it;
    if (res < 1e-10) {
      out.converged = true;
      return out;
    }
    const VectorXd d = out.lam.cwiseQuotient(w);
    MatrixXd K = MatrixXd::Zero(n + me, n + me);
    K.topLeftCorner(n, n) = p.H + p.G.transpose() * d.asDiagonal() * p.G;
    K.topRightCorner(n, me) = -p.E.transpose();
    K.bottomLeftCorner(me, n) = p.E;
    const Eigen::PartialPivLU<MatrixXd> lu(K);
    // Direction for complementarity target rc (w o lam + rc -> 0 linearised).
    const auto direction = [&](const VectorXd& rc, VectorXd& dz, VectorXd& dy, VectorXd& dw,
                               VectorXd& dlam) {
      VectorXd rhs(n + me);
      rhs.head(n) = -rd - p.G.transpose() * (rc + out.lam.cwiseProduct(ri)).cwiseQuotient(w);
      rhs.tail(me) = -re;
      const VectorXd sol = lu.solve(rhs);
      dz = sol.head(n);
      dy = sol.tail(me);
      dw = p.G * dz + ri;
      dlam = -(rc + out.lam.cwiseProduct(dw)).cwiseQuotient(w);
    };
    const auto step = [&](const VectorXd& dw, const VectorXd& dlam) {
      double a = 1.0;
      for (int j = 0; j < mi; ++j) {
        if (dw(j) < 0) a = std::min(a, -w(j) / dw(j));
        if (dlam(j) < 0) a = std::min(a, -out.lam(j) / dlam(j));
      }
      return a;
    };
    VectorXd dz, dy, dw, dlam;
    VectorXd rc = w.cwiseProduct(out.lam);
    direction(rc, dz, dy, dw, dlam);
    if (mi > 0) {
      const double a_aff = step(dw, dlam);
      const double mu_aff = (w + a_aff * dw).dot(out.lam + a_aff * dlam) / mi;
      const double sigma = std::pow(std::min(1.0, mu_aff / mu), 3);
      rc = (w.cwiseProduct(out.lam) + dw.cwiseProduct(dlam)).array() - sigma * mu;
      direction(rc, dz, dy, dw, dlam);
    }
    const double a = mi > 0 ? std::min(1.0, 0.99 * step(dw, dlam)) : 1.0;
    out.z += a * dz;
    out.y += a * dy;
    w += a * dw;
    out.lam += a * dlam;
  }
  return out;
}

// Dense form of an OcpQp, with index maps back to stages.
template <int NX, int NU, int NMAX>
struct DenseOcp {
  DenseQp qp;
  std::vector<int> off_u, off_x;  // off_x[0] unused (x_0 fixed)
  struct Soft {
    int k, i;
    bool lower;
    int var;
  };
  std::vector<Soft> soft;

  explicit DenseOcp(const OcpQp<NX, NU, NMAX>& p) {
    const int N = p.N;
    off_u.assign(N, 0);
    off_x.assign(N + 1, -1);
    int n = 0;
    for (int k = 0; k < N; ++k) {
      off_u[k] = n;
      n += NU;
      off_x[k + 1] = n;
      n += NX;
    }
    const int n_primal = n;
    for (int k = 1; k <= N; ++k) {
      for (int i = 0; i < NX; ++i) {
        if (!p.soft_x[k](i)) continue;
        if (std::isfinite(p.lbx[k](i))) soft.push_back({k, i, true, n++});
        if (std::isfinite(p.ubx[k](i))) soft.push_back({k, i, false, n++});
      }
    }
    qp.H = MatrixXd::Zero(n, n);
    qp.f = VectorXd::Zero(n);
    for (int k = 0; k < N; ++k) {
      const int iu = off_u[k];
      qp.H.block(iu, iu, NU, NU) += p.R[k];
      qp.f.segment(iu, NU) += p.r[k];
      if (k == 0) {
        qp.f.segment(iu, NU) += MatrixXd(p.S[0]) * VectorXd(p.x0);
      } else {
        const int ix = off_x[k];
        qp.H.block(ix, ix, NX, NX) += p.Q[k];
        qp.H.block(iu, ix, NU, NX) += p.S[k];
        qp.H.block(ix, iu, NX, NU) += p.S[k].transpose();
        qp.f.segment(ix, NX) += p.q[k];
      }
    }
    qp.H.block(off_x[N], off_x[N], NX, NX) += p.Q[N];
    qp.f.segment(off_x[N], NX) += p.q[N];
    qp.E = MatrixXd::Zero(N * NX, n);
    qp.e = VectorXd::Zero(N * NX);
    for (int k = 0; k < N; ++k) {
      qp.E.block(k * NX, off_x[k + 1], NX, NX).setIdentity();
      qp.E.block(k * NX, off_u[k], NX, NU) = -p.B[k];
      qp.e.segment(k * NX, NX) = p.b[k];
      if (k == 0) {
        qp.e.segment(0, NX) += MatrixXd(p.A[0]) * VectorXd(p.x0);
      } else {
        qp.E.block(k * NX, off_x[k], NX, NX) = -p.A[k];
      }
    }
    std::vector<VectorXd> rows;
    std::vector<double> rhs;
    auto add_row = [&](int var, double sgn, double bnd, int slack_var) {
      VectorXd g = VectorXd::Zero(n);
      g(var) = sgn;
      if (slack_var >= 0) g(slack_var) = 1.0;
      rows.push_back(g);
      rhs.push_back(sgn * bnd);
    };
    for (int k = 0; k < N; ++k) {
      for (int i = 0; i < NU; ++i) {
        if (std::isfinite(p.lbu[k](i))) add_row(off_u[k] + i, 1.0, p.lbu[k](i), -1);
        if (std::isfinite(p.ubu[k](i))) add_row(off_u[k] + i, -1.0, p.ubu[k](i), -1);
      }
    }
    for (int k = 1; k <= N; ++k) {
      for (int i = 0; i < NX; ++i) {
        if (p.soft_x[k](i)) continue;
        if (std::isfinite(p.lbx[k](i))) add_row(off_x[k] + i, 1.0, p.lbx[k](i), -1);
        if (std::isfinite(p.ubx[k](i))) add_row(off_x[k] + i, -1.0, p.ubx[k](i), -1);
      }
    }
    for (const Soft& s : soft) {
      const double bnd = s.lower ? p.lbx[s.k](s.i) : p.ubx[s.k](s.i);
      add_row(off_x[s.k] + s.i, s.lower ? 1.0 : -1.0, bnd, s.var);
      add_row(s.var, 1.0, 0.0, -1);  // s >= 0
      qp.f(s.var) += s.lower ? p.zl[s.k](s.i) : p.zu[s.k](s.i);
      qp.H(s.var, s.var) += s.lower ? p.Zl[s.k](s.i) : p.Zu[s.k](s.i);
    }
    (void)n_primal;
    qp.G = MatrixXd::Zero(static_cast<int>(rows.size()), n);
    qp.h = VectorXd::Zero(static_cast<int>(rows.size()));
    for (size_t j = 0; j < rows.size(); ++j) {
      qp.G.row(static_cast<int>(j)) = rows[j].transpose();
      qp.h(static_cast<int>(j)) = rhs[j];
    }
  }

  // Scatter a dense result into an OcpQpSolution.
  void to_solution(const OcpQp<NX, NU, NMAX>& p, const DenseResult& r,
                   OcpQpSolution<NX, NU, NMAX>& sol) const {
    const int N = p.N;
    sol.x[0] = p.x0;
    for (int k = 0; k <= N; ++k) {
      sol.sl[k].setZero();
      sol.su[k].setZero();
    }
    for (int k = 0; k < N; ++k) {
      sol.u[k] = r.z.segment(off_u[k], NU);
      sol.x[k + 1] = r.z.segment(off_x[k + 1], NX);
      sol.pi[k] = r.y.segment(k * NX, NX);
    }
    for (const Soft& s : soft) (s.lower ? sol.sl : sol.su)[s.k](s.i) = r.z(s.var);
  }

  // Objective value of a solution (slack penalties included).
  double objective(const OcpQp<NX, NU, NMAX>& p, const OcpQpSolution<NX, NU, NMAX>& sol) const {
    VectorXd z = VectorXd::Zero(qp.H.rows());
    for (int k = 0; k < p.N; ++k) {
      z.segment(off_u[k], NU) = sol.u[k];
      z.segment(off_x[k + 1], NX) = sol.x[k + 1];
    }
    for (const Soft& s : soft) z(s.var) = (s.lower ? sol.sl : sol.su)[s.k](s.i);
    return 0.5 * z.dot(qp.H * z) + qp.f.dot(z);
  }
};

// Random problem with positive-definite stage Hessians [Q S'; S R] and moderately stable A.
template <int NX, int NU, int NMAX>
void random_problem(OcpQp<NX, NU, NMAX>& p, int N, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  auto rnd = [&](int r, int c) {
    MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = nd(gen);
    return m;
  };
  p.clear(N);
  p.x0 = rnd(NX, 1);
  for (int k = 0; k <= N; ++k) {
    const MatrixXd L = rnd(NX + NU, NX + NU);
    const MatrixXd H = L * L.transpose() / (NX + NU) + 0.5 * MatrixXd::Identity(NX + NU, NX + NU);
    p.Q[k] = H.topLeftCorner(NX, NX);
    p.q[k] = rnd(NX, 1);
    if (k < N) {
      p.S[k] = H.bottomLeftCorner(NU, NX);
      p.R[k] = H.bottomRightCorner(NU, NU);
      p.r[k] = rnd(NU, 1);
      p.A[k] = MatrixXd::Identity(NX, NX) + 0.3 / std::sqrt(double(NX)) * rnd(NX, NX);
      p.B[k] = rnd(NX, NU);
      p.b[k] = 0.1 * rnd(NX, 1);
    }
  }
}

}  // namespace apflight::qp::test
