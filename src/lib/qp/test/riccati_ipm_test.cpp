// SPDX-License-Identifier: BSD-3-Clause
#include "qp/riccati_ipm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "qp/bench/mpc_like_problem.hpp"
#include "qp/test/dense_reference.hpp"

namespace apflight::qp {
namespace {

using test::DenseOcp;
using test::random_problem;
using test::solve_dense;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Everything the solver tests need for one problem size, allocated once (the objects are big).
template <int NX, int NU, int NMAX>
struct Fixture {
  using Qp = OcpQp<NX, NU, NMAX>;
  using Sol = OcpQpSolution<NX, NU, NMAX>;
  std::unique_ptr<Qp> qp = std::make_unique<Qp>();
  std::unique_ptr<Sol> sol = std::make_unique<Sol>();
  std::unique_ptr<Sol> ref = std::make_unique<Sol>();
  std::unique_ptr<RiccatiIpm<NX, NU, NMAX>> ipm = std::make_unique<RiccatiIpm<NX, NU, NMAX>>();
  IpmInfo info;

  QpStatus solve(const IpmSettings& s = {}) { return ipm->solve(*qp, *sol, s, &info); }

  // Dense reference solution into *ref; returns the dense objective.
  double reference() {
    DenseOcp<NX, NU, NMAX> d(*qp);
    const auto r = solve_dense(d.qp);
    EXPECT_TRUE(r.converged) << "dense reference did not converge";
    d.to_solution(*qp, r, *ref);
    return d.objective(*qp, *ref);
  }
  double objective(const Sol& s) { return DenseOcp<NX, NU, NMAX>(*qp).objective(*qp, s); }

  void expect_matches_reference(double tol, bool check_pi = true) {
    for (int k = 0; k <= qp->N; ++k) {
      EXPECT_LE((sol->x[k] - ref->x[k]).template lpNorm<Eigen::Infinity>(), tol) << "x k=" << k;
      EXPECT_LE((sol->sl[k] - ref->sl[k]).template lpNorm<Eigen::Infinity>(), tol) << "k=" << k;
      EXPECT_LE((sol->su[k] - ref->su[k]).template lpNorm<Eigen::Infinity>(), tol) << "k=" << k;
      if (k < qp->N) {
        EXPECT_LE((sol->u[k] - ref->u[k]).template lpNorm<Eigen::Infinity>(), tol) << "u k=" << k;
        if (check_pi) {
          EXPECT_LE((sol->pi[k] - ref->pi[k]).template lpNorm<Eigen::Infinity>(), tol * 10)
              << "pi k=" << k;
        }
      }
    }
  }

  // Independent KKT check of the returned primal-dual point with the solver's bound multipliers:
  // stationarity, dynamics, bounds, complementarity (hard bounds only; soft ones are checked
  // against the dense reference).
  void expect_kkt(double tol) {
    // Stationarity relative to the size of the cost gradient (as the solver's stop test).
    double scale = 1.0;
    for (int k = 0; k < qp->N; ++k) {
      scale = std::max(scale, (qp->R[k] * sol->u[k] + qp->S[k] * sol->x[k] + qp->r[k])
                                  .template lpNorm<Eigen::Infinity>());
    }
    std::array<typename Qp::VecU, NMAX> llu, lu;
    std::array<typename Qp::VecX, NMAX + 1> llx, lx;
    ipm->bound_multipliers(llu, lu, llx, lx);
    const int N = qp->N;
    const Qp& p = *qp;
    const Sol& s = *sol;
    EXPECT_LE((s.x[0] - p.x0).template lpNorm<Eigen::Infinity>(), 0.0);
    for (int k = 0; k < N; ++k) {
      const typename Qp::VecX dyn = p.A[k] * s.x[k] + p.B[k] * s.u[k] + p.b[k] - s.x[k + 1];
      EXPECT_LE(dyn.template lpNorm<Eigen::Infinity>(), tol) << "dynamics k=" << k;
      const typename Qp::VecU gu = p.R[k] * s.u[k] + p.S[k] * s.x[k] + p.r[k] +
                                   p.B[k].transpose() * s.pi[k] - llu[k] + lu[k];
      EXPECT_LE(gu.template lpNorm<Eigen::Infinity>(), tol * scale) << "grad u k=" << k;
      for (int i = 0; i < NU; ++i) {
        EXPECT_GE(s.u[k](i), p.lbu[k](i) - tol);
        EXPECT_LE(s.u[k](i), p.ubu[k](i) + tol);
        EXPECT_GE(llu[k](i), 0.0);
        EXPECT_GE(lu[k](i), 0.0);
        if (std::isfinite(p.lbu[k](i))) {
          EXPECT_LE(llu[k](i) * (s.u[k](i) - p.lbu[k](i)), 1e-5 * (1 + llu[k](i)));
        }
        if (std::isfinite(p.ubu[k](i))) {
          EXPECT_LE(lu[k](i) * (p.ubu[k](i) - s.u[k](i)), 1e-5 * (1 + lu[k](i)));
        }
      }
    }
    for (int k = 1; k <= N; ++k) {
      typename Qp::VecX gx = p.Q[k] * s.x[k] + p.q[k] - s.pi[k - 1] - llx[k] + lx[k];
      if (k < N) gx += p.S[k].transpose() * s.u[k] + p.A[k].transpose() * s.pi[k];
      EXPECT_LE(gx.template lpNorm<Eigen::Infinity>(), tol * scale) << "grad x k=" << k;
      for (int i = 0; i < NX; ++i) {
        if (p.soft_x[k](i)) continue;
        EXPECT_GE(s.x[k](i), p.lbx[k](i) - tol);
        EXPECT_LE(s.x[k](i), p.ubx[k](i) + tol);
        if (std::isfinite(p.lbx[k](i))) {
          EXPECT_LE(llx[k](i) * (s.x[k](i) - p.lbx[k](i)), 1e-5 * (1 + llx[k](i)));
        }
        if (std::isfinite(p.ubx[k](i))) {
          EXPECT_LE(lx[k](i) * (p.ubx[k](i) - s.x[k](i)), 1e-5 * (1 + lx[k](i)));
        }
      }
    }
  }

  void expect_finite() {
    for (int k = 0; k <= qp->N; ++k) {
      EXPECT_TRUE(sol->x[k].allFinite() && sol->sl[k].allFinite() && sol->su[k].allFinite());
      if (k < qp->N) {
        EXPECT_TRUE(sol->u[k].allFinite() && sol->pi[k].allFinite());
      }
    }
  }

  // Equality, inequality and complementarity residuals to 1e-8; the (absolute) stationarity
  // residual to stat_tol (the solver tests it relative to the cost gradient).
  void expect_converged_info(double stat_tol = 1e-8) {
    EXPECT_LE(info.res_stationarity, stat_tol);
    EXPECT_LE(info.res_equality, 1e-8);
    EXPECT_LE(info.res_inequality, 1e-8);
    EXPECT_LE(info.res_complementarity, 1e-8);
  }

  // Boxes around a feasible trajectory (random inputs inside the input box, simulated states):
  // always feasible, and tight enough that many bounds are active at the optimum.
  void add_feasible_bounds(double u_box, double x_margin, int n_state_bounds, bool soft,
                           unsigned seed) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> ud(-0.5 * u_box, 0.5 * u_box);
    Qp& p = *qp;
    typename Qp::VecX x = p.x0;
    for (int k = 0; k < p.N; ++k) {
      typename Qp::VecU u;
      for (int i = 0; i < NU; ++i) u(i) = ud(gen);
      p.lbu[k].setConstant(-u_box);
      p.ubu[k].setConstant(u_box);
      x = (p.A[k] * x + p.B[k] * u + p.b[k]).eval();
      for (int i = 0; i < n_state_bounds; ++i) {
        p.lbx[k + 1](i) = x(i) - x_margin;
        p.ubx[k + 1](i) = x(i) + x_margin;
        p.soft_x[k + 1](i) = soft;
        p.zl[k + 1](i) = p.zu[k + 1](i) = soft ? 1.0 : 0.0;
        p.Zl[k + 1](i) = p.Zu[k + 1](i) = soft ? 10.0 : 0.0;
      }
    }
  }

  int count_active(double tol) const {
    int n = 0;
    for (int k = 0; k < qp->N; ++k) {
      for (int i = 0; i < NU; ++i) {
        n += std::abs(sol->u[k](i) - qp->lbu[k](i)) < tol ? 1 : 0;
        n += std::abs(sol->u[k](i) - qp->ubu[k](i)) < tol ? 1 : 0;
      }
      for (int i = 0; i < NX; ++i) {
        n += std::abs(sol->x[k + 1](i) - qp->lbx[k + 1](i)) < tol ? 1 : 0;
        n += std::abs(sol->x[k + 1](i) - qp->ubx[k + 1](i)) < tol ? 1 : 0;
      }
    }
    return n;
  }
};

// Double integrator over 6 stages, |u| <= 1, identity costs (the small hard-bounded problem of
// several tests below).
void make_double_integrator(OcpQp<2, 1, 6>& p) {
  p.clear(6);
  for (int k = 0; k < 6; ++k) {
    p.A[k] << 1, 1, 0, 1;
    p.B[k] << 0.5, 1;
    p.R[k].setIdentity();
    p.lbu[k].setConstant(-1);
    p.ubu[k].setConstant(1);
  }
  for (int k = 0; k <= 6; ++k) p.Q[k].setIdentity();
}

template <typename F>
void check_unconstrained(F& f, int N, unsigned seed) {
  random_problem(*f.qp, N, seed);
  ASSERT_EQ(f.solve(), QpStatus::kSuccess);
  f.expect_converged_info();
  f.reference();
  f.expect_matches_reference(1e-8);
  EXPECT_EQ(f.info.iterations, 1);  // an equality-constrained QP is one Newton step
}

TEST(RiccatiIpm, UnconstrainedMatchesDenseKkt) {
  static Fixture<3, 2, 8> small;
  for (unsigned seed = 1; seed <= 5; ++seed) check_unconstrained(small, 1 + seed, seed);
  check_unconstrained(small, 1, 11);  // N = 1
  check_unconstrained(small, 8, 12);  // N = NMAX
  static Fixture<18, 4, 20> mpc;
  check_unconstrained(mpc, 20, 7);
}

TEST(RiccatiIpm, HardBoundsMatchDenseReference) {
  static Fixture<4, 2, 10> f;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    random_problem(*f.qp, 10, seed);
    f.add_feasible_bounds(0.5, 0.05, 2, false, seed + 100);
    ASSERT_EQ(f.solve(), QpStatus::kSuccess) << "seed " << seed;
    f.expect_converged_info(1e-6);
    f.expect_kkt(1e-7);
    const double ref_obj = f.reference();
    EXPECT_NEAR(f.objective(*f.sol), ref_obj, 1e-7 * (1.0 + std::abs(ref_obj)));
    f.expect_matches_reference(1e-4, false);  // bound multipliers make pi non-unique
    EXPECT_GT(f.count_active(1e-6), 2) << "test problem should have active bounds";
  }
}

TEST(RiccatiIpm, MpcSizeBoundedMatchesDenseReference) {
  static Fixture<18, 4, 20> f;
  random_problem(*f.qp, 20, 3);
  f.add_feasible_bounds(0.6, 0.1, 7, false, 33);
  ASSERT_EQ(f.solve(), QpStatus::kSuccess);
  f.expect_converged_info(1e-6);
  f.expect_kkt(1e-7);
  const double ref_obj = f.reference();
  EXPECT_NEAR(f.objective(*f.sol), ref_obj, 1e-7 * (1.0 + std::abs(ref_obj)));
  f.expect_matches_reference(1e-4, false);
  EXPECT_GT(f.count_active(1e-6), 5);
}

TEST(RiccatiIpm, MpcLikeProblemConvergesQuicklyAndMatchesReference) {
  static Fixture<18, 4, 20> f;
  bench::make_mpc_like_problem(*f.qp);
  ASSERT_EQ(f.solve(), QpStatus::kSuccess);
  f.expect_converged_info(1e-6);
  EXPECT_LE(f.info.iterations, 20);
  const double obj = f.objective(*f.sol);
  const double ref_obj = f.reference();
  EXPECT_NEAR(obj, ref_obj, 1e-7 * (1.0 + std::abs(ref_obj)));
  f.expect_matches_reference(1e-5, false);
  EXPECT_GT(f.count_active(1e-6), 3);
}

TEST(RiccatiIpm, InactiveBoundsGiveUnconstrainedSolution) {
  static Fixture<5, 3, 12> f;
  random_problem(*f.qp, 12, 21);
  ASSERT_EQ(f.solve(), QpStatus::kSuccess);
  const auto unconstrained = *f.sol;
  for (int k = 0; k < 12; ++k) {
    f.qp->lbu[k] = unconstrained.u[k].array() - 10.0;
    f.qp->ubu[k] = unconstrained.u[k].array() + 10.0;
    f.qp->lbx[k + 1] = unconstrained.x[k + 1].array() - 10.0;
    f.qp->ubx[k + 1] = unconstrained.x[k + 1].array() + 10.0;
    f.qp->soft_x[k + 1](0) = true;  // soft and hard, both inactive
    f.qp->zl[k + 1](0) = f.qp->zu[k + 1](0) = 1.0;
    f.qp->Zl[k + 1](0) = f.qp->Zu[k + 1](0) = 1.0;
  }
  ASSERT_EQ(f.solve(), QpStatus::kSuccess);
  EXPECT_EQ(f.ipm->num_inequalities(), 12 * 2 * (3 + 5));
  *f.ref = unconstrained;
  f.expect_matches_reference(1e-7);
  for (int k = 1; k <= 12; ++k) {
    EXPECT_LE(f.sol->sl[k].cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LE(f.sol->su[k].cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(RiccatiIpm, InfeasibleHardBoundsReported) {
  static Fixture<2, 1, 6> f;
  auto& p = *f.qp;
  // Double integrator, |u| <= 1, but x_2 >= 5 from rest is unreachable (x_2 <= 0.5 * 1).
  make_double_integrator(p);
  p.lbx[1](0) = 5.0;
  const auto before = *f.sol;
  EXPECT_EQ(f.solve(), QpStatus::kInfeasible);
  for (int k = 0; k <= 6; ++k) EXPECT_EQ(f.sol->x[k], before.x[k]);  // unchanged
  // The same bound softened is solvable, with a finite slack close to 5 - 0.5.
  p.soft_x[1](0) = true;
  p.zl[1](0) = 10.0;
  p.Zl[1](0) = 100.0;
  ASSERT_EQ(f.solve(), QpStatus::kSuccess);
  EXPECT_GT(f.sol->sl[1](0), 4.0);
  EXPECT_LT(f.sol->sl[1](0), 4.6);
  // A second geometry: a box that the dynamics push out of (x_3 bounded both sides far apart
  // from any reachable value at a later stage).
  p.soft_x[1](0) = false;
  p.lbx[1](0) = -kInf;
  p.lbx[4](1) = 10.0;
  EXPECT_EQ(f.solve(), QpStatus::kInfeasible);
}

TEST(RiccatiIpm, DegenerateHessianAndDependentConstraints) {
  static Fixture<3, 2, 6> f;
  auto& p = *f.qp;
  random_problem(p, 6, 5);
  for (int k = 0; k <= 6; ++k) {
    p.Q[k].setZero();
    p.Q[k](0, 0) = 1.0;  // states 1, 2 free of cost: bounded only by the bounds below
    if (k < 6) {
      p.S[k].setZero();
      p.R[k].setZero();
      p.R[k](0, 0) = 1.0;  // input 1 free of cost, bounded by its box
      p.r[k] << 0.3, -1.0;
      p.lbu[k].setConstant(-1.0);
      p.ubu[k].setConstant(1.0);
    }
    if (k >= 1) {
      p.lbx[k].setConstant(-3.0);
      p.ubx[k].setConstant(3.0);
      p.q[k] << 0.1, 1.0, -1.0;  // linear cost pushes states 1, 2 onto their bounds
    }
  }
  // Input 0 of stage 0 fixed by lb = ub, and x_1 bounded exactly where that input puts it:
  // linearly dependent active constraints.
  p.lbu[0](0) = p.ubu[0](0) = 0.2;
  ASSERT_EQ(f.solve(), QpStatus::kSuccess);
  f.expect_converged_info();
  // The optimum need not be unique here (linear cost on free directions): the KKT conditions
  // with the solver's multipliers (convex QP: sufficient for optimality) are the reference.
  f.expect_kkt(1e-7);
  EXPECT_NEAR(f.sol->u[0](0), 0.2, 1e-8);
  const typename Fixture<3, 2, 6>::Qp::VecX x1 = p.A[0] * p.x0 + p.B[0] * f.sol->u[0] + p.b[0];
  p.lbx[1] = p.ubx[1] = x1;  // all of x_1 pinned: dependent on the dynamics and u_0 bounds
  ASSERT_EQ(f.solve(), QpStatus::kSuccess);
  f.expect_kkt(1e-7);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f.sol->x[1](i), x1(i), 1e-8);
}

TEST(RiccatiIpm, IllConditionedHessian) {
  static Fixture<4, 2, 8> f;
  auto& p = *f.qp;
  random_problem(p, 8, 9);
  std::mt19937 gen(4);
  for (int k = 0; k <= 8; ++k) {
    // Q, R with eigenvalues from 1e-4 to 1e4 (condition number 1e8) in random bases.
    Eigen::Matrix4d u4 = Eigen::Matrix4d::Random().householderQr().householderQ();
    p.Q[k] = u4 * Eigen::Vector4d(1e4, 1.0, 1e-2, 1e-4).asDiagonal() * u4.transpose();
    if (k < 8) {
      Eigen::Matrix2d u2 = Eigen::Matrix2d::Random().householderQr().householderQ();
      p.R[k] = u2 * Eigen::Vector2d(1e4, 1e-4).asDiagonal() * u2.transpose();
      p.S[k].setZero();
    }
  }
  f.add_feasible_bounds(0.5, 0.1, 2, false, 77);
  IpmSettings s;
  s.max_iterations = 60;  // the cold start is poorly scaled for a 1e4 Hessian
  ASSERT_EQ(f.solve(s), QpStatus::kSuccess);
  f.expect_kkt(1e-7);
  const double obj = f.objective(*f.sol);
  const double ref_obj = f.reference();
  EXPECT_NEAR(obj, ref_obj, 1e-7 * (1.0 + std::abs(ref_obj)));
  f.expect_matches_reference(1e-4, false);
}

TEST(RiccatiIpm, ConflictingSoftBoundsTradeOffLikeReference) {
  static Fixture<4, 2, 10> f;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    random_problem(*f.qp, 10, seed);
    f.add_feasible_bounds(0.3, 0.02, 3, true, seed + 10);
    auto& p = *f.qp;
    for (int k = 1; k <= 10; ++k) {
      // state 3: soft lower bound above soft upper bound (can never both hold)
      p.lbx[k](3) = 0.5;
      p.ubx[k](3) = -0.5;
      p.soft_x[k](3) = true;
      p.zl[k](3) = 2.0;
      p.zu[k](3) = 1.0;
      p.Zl[k](3) = 3.0;
      p.Zu[k](3) = 5.0;
    }
    ASSERT_EQ(f.solve(), QpStatus::kSuccess) << "seed " << seed;
    f.expect_converged_info(1e-6);
    f.expect_finite();
    const double obj = f.objective(*f.sol);
    const double ref_obj = f.reference();
    EXPECT_NEAR(obj, ref_obj, 1e-7 * (1.0 + std::abs(ref_obj)));
    f.expect_matches_reference(1e-4, false);
    for (int k = 1; k <= 10; ++k) {
      EXPECT_GT(f.sol->sl[k](3) + f.sol->su[k](3), 1.0 - 1e-6);  // total violation >= 1
    }
  }
}

// The finiteness check takes one sum when it is finite and looks at every coefficient only when
// it is not: coefficients whose sum overflows are still finite.
TEST(RiccatiIpm, FiniteCheckOfLargeCoefficientsWhoseSumOverflows) {
  using apflight::qp::detail::all_finite;
  Eigen::Matrix<double, 2, 2> m;
  m << 1e308, 1e308, 1e308, 1.0;
  ASSERT_FALSE(std::isfinite(m.sum()));
  EXPECT_TRUE(all_finite(m));
  m(1, 1) = kInf;
  EXPECT_FALSE(all_finite(m));
  m << 1.0, -kInf, kInf, 1.0;  // the sum is NaN
  EXPECT_FALSE(all_finite(m));
  m << 1.0, 2.0, std::numeric_limits<double>::quiet_NaN(), 3.0;
  EXPECT_FALSE(all_finite(m));
  m.setConstant(-2.5);
  EXPECT_TRUE(all_finite(m));
}

TEST(RiccatiIpm, InvalidInputRejectedAndSolutionUnchanged) {
  static Fixture<3, 2, 6> f;
  random_problem(*f.qp, 6, 1);
  ASSERT_EQ(f.solve(), QpStatus::kSuccess);
  const auto good = *f.sol;
  const auto expect_invalid = [&](auto mutate) {
    random_problem(*f.qp, 6, 1);
    mutate(*f.qp);
    EXPECT_EQ(f.solve(), QpStatus::kInvalidInput);
    for (int k = 0; k <= 6; ++k) EXPECT_EQ(f.sol->x[k], good.x[k]);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&](auto& p) { p.A[3](1, 2) = nan; });
  expect_invalid([&](auto& p) { p.B[1](0, 0) = -kInf; });
  // Large entries of opposite sign whose sum is still finite hide nothing: the one NaN shows.
  expect_invalid([&](auto& p) {
    p.S[2](0, 0) = 1e308;
    p.S[2](1, 0) = -1e308;
    p.S[2](0, 1) = nan;
  });
  expect_invalid([&](auto& p) { p.Q[6](0, 0) = nan; });
  expect_invalid([&](auto& p) { p.x0(1) = kInf; });
  expect_invalid([&](auto& p) { p.r[0](1) = nan; });
  expect_invalid([&](auto& p) { p.lbu[2](0) = nan; });
  expect_invalid([&](auto& p) { p.lbu[2](0) = 1.0, p.ubu[2](0) = 0.0; });
  expect_invalid([&](auto& p) { p.lbx[2](1) = 1.0, p.ubx[2](1) = 0.0; });
  expect_invalid([&](auto& p) { p.lbx[2](1) = kInf; });
  expect_invalid([&](auto& p) { p.N = 0; });
  expect_invalid([&](auto& p) { p.N = 7; });
  expect_invalid([&](auto& p) {
    p.soft_x[3](0) = true;
    p.lbx[3](0) = 0.0;
    p.Zl[3](0) = -1.0;
  });
}

TEST(RiccatiIpm, TimeBudgetAndIterationLimitReturnFiniteBestIterate) {
  static Fixture<18, 4, 20> f;
  bench::make_mpc_like_problem(*f.qp);
  IpmSettings s;
  s.time_budget_us = 1e-6;  // expires during the first iteration
  EXPECT_EQ(f.solve(s), QpStatus::kTimeBudget);
  EXPECT_EQ(f.info.iterations, 1);
  f.expect_finite();
  s = IpmSettings{};
  s.max_iterations = 3;
  EXPECT_EQ(f.solve(s), QpStatus::kMaxIterations);
  EXPECT_EQ(f.info.iterations, 3);
  f.expect_finite();
  EXPECT_TRUE(std::isfinite(f.info.res_stationarity));
}

TEST(RiccatiIpm, WarmStartFromSolutionConverges) {
  static Fixture<18, 4, 20> f;
  bench::make_mpc_like_problem(*f.qp);
  ASSERT_EQ(f.solve(), QpStatus::kSuccess);
  const auto cold = *f.sol;
  const int cold_iterations = f.info.iterations;
  IpmSettings s;
  s.warm_start = true;
  ASSERT_EQ(f.solve(s), QpStatus::kSuccess);
  EXPECT_LE(f.info.iterations, cold_iterations + 2);
  *f.ref = cold;
  f.expect_matches_reference(1e-6, false);
  // A NaN warm-start guess falls back to the cold start.
  f.sol->x[3](2) = std::numeric_limits<double>::quiet_NaN();
  ASSERT_EQ(f.solve(s), QpStatus::kSuccess);
  f.expect_matches_reference(1e-6, false);
}

// A sequence of neighbouring problems, as real-time iteration produces them: the initial state
// moves a little each time. The dual warm start must give the same solutions as cold starts
// (the cold solver is checked against the dense reference above) in fewer iterations.
TEST(RiccatiIpm, DualWarmStartAlongASequenceMatchesReferenceInFewerIterations) {
  static Fixture<18, 4, 20> f;
  bench::make_mpc_like_problem(*f.qp);
  const auto x0 = f.qp->x0;
  IpmSettings warm;
  warm.warm_start_dual_mu = 1e-2;
  int cold_total = 0, warm_total = 0;
  for (int step = 0; step < 6; ++step) {
    f.qp->x0 = x0 * (1.0 + 0.02 * step);
    static RiccatiIpm<18, 4, 20> cold_ipm;
    static OcpQpSolution<18, 4, 20> cold_sol;
    IpmInfo cold_info;
    ASSERT_EQ(cold_ipm.solve(*f.qp, cold_sol, {}, &cold_info), QpStatus::kSuccess);
    ASSERT_EQ(f.solve(warm), QpStatus::kSuccess) << "step " << step;
    EXPECT_EQ(f.info.dual_warm_started, step > 0) << "step " << step;
    cold_total += cold_info.iterations;
    warm_total += f.info.iterations;
    // Same optimum: equal objectives (relative) and the warm point meets the KKT conditions.
    const double cold_objective = f.objective(cold_sol);
    EXPECT_NEAR(f.objective(*f.sol), cold_objective,
                1e-8 * std::max(1.0, std::abs(cold_objective)));
    f.expect_kkt(1e-6);
  }
  EXPECT_LT(warm_total, cold_total);
}

// The saved multipliers are only used for a problem with the same bound layout, and not after
// a failed solve; shifting them keeps the solve correct.
TEST(RiccatiIpm, DualWarmStartOnlyWithMatchingLayoutAndAfterSuccess) {
  static Fixture<2, 1, 6> f;
  auto& p = *f.qp;
  make_double_integrator(p);
  p.x0 << 3.0, -1.0;
  IpmSettings warm;
  warm.warm_start_dual_mu = 1e-2;
  ASSERT_EQ(f.solve(warm), QpStatus::kSuccess);
  EXPECT_FALSE(f.info.dual_warm_started);  // nothing saved yet
  ASSERT_EQ(f.solve(warm), QpStatus::kSuccess);
  EXPECT_TRUE(f.info.dual_warm_started);
  f.reference();
  f.expect_matches_reference(1e-6);
  // A new bound changes the layout: cold start, still the reference solution.
  p.lbx[3](1) = -0.5;
  ASSERT_EQ(f.solve(warm), QpStatus::kSuccess);
  EXPECT_FALSE(f.info.dual_warm_started);
  f.reference();
  f.expect_matches_reference(1e-6);
  // Shifted multipliers (stages 1..5 share the layout only where the new bound is absent).
  f.ipm->shift_dual_warm_start(1);
  ASSERT_EQ(f.solve(warm), QpStatus::kSuccess);
  EXPECT_TRUE(f.info.dual_warm_started);
  f.expect_matches_reference(1e-6);
  // After an infeasible problem nothing is reused.
  p.lbx[1](0) = 5.0;
  EXPECT_EQ(f.solve(warm), QpStatus::kInfeasible);
  p.lbx[1](0) = -kInf;
  ASSERT_EQ(f.solve(warm), QpStatus::kSuccess);
  EXPECT_FALSE(f.info.dual_warm_started);
  f.expect_matches_reference(1e-6);
  // Cleared explicitly: cold.
  f.ipm->clear_dual_warm_start();
  ASSERT_EQ(f.solve(warm), QpStatus::kSuccess);
  EXPECT_FALSE(f.info.dual_warm_started);
}

}  // namespace
}  // namespace apflight::qp
