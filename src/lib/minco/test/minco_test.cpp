// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>
#include <limits>

#include <Eigen/Dense>
#include <cmath>

#include "minco/banded_lu.hpp"
#include "minco/minco_s4.hpp"

using apflight::minco::BandedLu;
using apflight::minco::BoundaryPvaj;
using apflight::minco::d_duration_d_tau;
using apflight::minco::duration_from_tau;
using apflight::minco::MincoS4;
using apflight::minco::tau_from_duration;

namespace {

struct Problem {
  BoundaryPvaj head, tail;
  Eigen::Matrix3Xd q;
  Eigen::VectorXd t;
};

Problem make_problem(int m, unsigned seed) {
  std::srand(seed);
  Problem p;
  p.head = BoundaryPvaj::Random();
  p.tail = BoundaryPvaj::Random();
  p.tail.col(0) += Eigen::Vector3d(5.0 * m, 1.0, -2.0);
  p.q.resize(3, m - 1);
  for (int i = 0; i < m - 1; ++i) {
    p.q.col(i) = Eigen::Vector3d(5.0 * (i + 1), 0.0, 0.0) + 2.0 * Eigen::Vector3d::Random();
  }
  p.t = (Eigen::VectorXd::Random(m).array() * 0.5 + 1.2).matrix();
  return p;
}

// Sampled nonlinear cost of v, a, j with trapezoidal weights, the kind the planner uses:
// f = sqrt(1 + |v|^2) + 0.3 sin(a_x + a_z) + 0.05 (j . u)^2.
struct SampledCost {
  static constexpr int kSamples = 12;
  Eigen::Vector3d u{0.3, -0.5, 0.8};
  double f(const Eigen::Vector3d& v, const Eigen::Vector3d& a, const Eigen::Vector3d& j,
           Eigen::Vector3d* gv, Eigen::Vector3d* ga, Eigen::Vector3d* gj) const {
    const double r = std::sqrt(1.0 + v.squaredNorm());
    *gv = v / r;
    *ga = 0.3 * std::cos(a.x() + a.z()) * Eigen::Vector3d(1, 0, 1);
    *gj = 0.1 * j.dot(u) * u;
    return r + 0.3 * std::sin(a.x() + a.z()) + 0.05 * std::pow(j.dot(u), 2);
  }
  // Value and partial gradients (at fixed coefficients) of the sampled cost.
  double eval(const MincoS4& mc, Eigen::MatrixX3d* gc, Eigen::VectorXd* gt) const {
    double total = 0.0;
    gc->setZero(8 * mc.num_pieces(), 3);
    gt->setZero(mc.num_pieces());
    for (int i = 0; i < mc.num_pieces(); ++i) {
      const double ti = mc.durations_s()(i);
      for (int k = 0; k <= kSamples; ++k) {
        const double w = (k == 0 || k == kSamples) ? 0.5 : 1.0;
        const double frac = static_cast<double>(k) / kSamples;
        const double s = frac * ti;
        Eigen::Vector3d gv, ga, gj;
        const Eigen::Vector3d v = mc.evaluate(i, s, 1), a = mc.evaluate(i, s, 2),
                              j = mc.evaluate(i, s, 3);
        const double fv = f(v, a, j, &gv, &ga, &gj);
        const double dt = ti / kSamples;
        total += w * dt * fv;
        // d v / d c_n = n s^(n-1), etc.
        for (int n = 0; n < 8; ++n) {
          const double b1 = n >= 1 ? n * std::pow(s, n - 1) : 0.0;
          const double b2 = n >= 2 ? n * (n - 1) * std::pow(s, n - 2) : 0.0;
          const double b3 = n >= 3 ? n * (n - 1) * (n - 2) * std::pow(s, n - 3) : 0.0;
          gc->row(8 * i + n) += w * dt * (b1 * gv + b2 * ga + b3 * gj).transpose();
        }
        const Eigen::Vector3d sn = mc.evaluate(i, s, 4);
        (*gt)(i) += w * fv / kSamples + w * dt * frac * (gv.dot(a) + ga.dot(j) + gj.dot(sn));
      }
    }
    return total;
  }
};

enum class CostKind { kEnergy, kSampled };

double cost_of(const Problem& p, CostKind kind) {
  MincoS4 mc;
  EXPECT_TRUE(mc.setup(p.head, p.tail, static_cast<int>(p.t.size())));
  EXPECT_TRUE(mc.generate(p.q, p.t));
  if (kind == CostKind::kEnergy) return mc.energy();
  Eigen::MatrixX3d gc;
  Eigen::VectorXd gt;
  return SampledCost{}.eval(mc, &gc, &gt);
}

void check_gradient(CostKind kind) {
  const Problem p = make_problem(5, 7);
  const int m = 5;
  MincoS4 mc;
  ASSERT_TRUE(mc.setup(p.head, p.tail, m));
  ASSERT_TRUE(mc.generate(p.q, p.t));
  Eigen::MatrixX3d gc = Eigen::MatrixX3d::Zero(8 * m, 3);
  Eigen::VectorXd gt = Eigen::VectorXd::Zero(m);
  if (kind == CostKind::kEnergy) {
    mc.add_energy_partial_gradient(&gc, &gt);
  } else {
    SampledCost{}.eval(mc, &gc, &gt);
  }
  Eigen::Matrix3Xd gq;
  Eigen::VectorXd gT;
  mc.propagate_gradient(gc, gt, &gq, &gT);
  const double h = 1e-6;
  for (int i = 0; i < m - 1; ++i) {
    for (int d = 0; d < 3; ++d) {
      Problem pp = p, pm = p;
      pp.q(d, i) += h;
      pm.q(d, i) -= h;
      const double fd = (cost_of(pp, kind) - cost_of(pm, kind)) / (2 * h);
      EXPECT_NEAR(gq(d, i), fd, 1e-5 * std::max(1.0, std::abs(fd))) << "q " << i << "," << d;
    }
  }
  for (int i = 0; i < m; ++i) {
    Problem pp = p, pm = p;
    pp.t(i) += h;
    pm.t(i) -= h;
    const double fd = (cost_of(pp, kind) - cost_of(pm, kind)) / (2 * h);
    EXPECT_NEAR(gT(i), fd, 1e-5 * std::max(1.0, std::abs(fd))) << "T " << i;
  }
}

}  // namespace

TEST(Minco, InterpolatesAndIsC6AtJoints) {
  const Problem p = make_problem(6, 1);
  MincoS4 mc;
  ASSERT_TRUE(mc.setup(p.head, p.tail, 6));
  ASSERT_TRUE(mc.generate(p.q, p.t));
  for (int d = 0; d < 4; ++d) {
    EXPECT_TRUE(mc.evaluate(0, 0.0, d).isApprox(p.head.col(d), 1e-9)) << d;
    EXPECT_TRUE(mc.evaluate(5, p.t(5), d).isApprox(p.tail.col(d), 1e-9)) << d;
  }
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(mc.evaluate(i, p.t(i), 0).isApprox(p.q.col(i), 1e-9));
    for (int d = 0; d <= 6; ++d) {
      const Eigen::Vector3d left = mc.evaluate(i, p.t(i), d), right = mc.evaluate(i + 1, 0.0, d);
      EXPECT_LT((left - right).norm(), 1e-7 * std::max(1.0, left.norm())) << i << " d=" << d;
    }
  }
  // The 7th derivative generally jumps: minimum snap is exactly C^6.
  double jump = 0.0;
  for (int i = 0; i < 5; ++i) {
    jump = std::max(jump, (mc.evaluate(i, p.t(i), 7) - mc.evaluate(i + 1, 0.0, 7)).norm());
  }
  EXPECT_GT(jump, 1e-3);
  apflight::trajectory::PolyTrajectory traj;
  ASSERT_TRUE(mc.to_trajectory(&traj));
  EXPECT_NEAR(traj.total_duration_s(), p.t.sum(), 1e-12);
  EXPECT_TRUE(traj.position(p.t(0) + p.t(1)).isApprox(p.q.col(1), 1e-9));
}

// Independent reference: minimise the snap energy subject to interpolation, boundary and C^3
// continuity constraints via a dense KKT system. MINCO must return the same spline.
TEST(Minco, MatchesDenseMinimumSnapQp) {
  const int m = 4;
  const Problem p = make_problem(m, 3);
  MincoS4 mc;
  ASSERT_TRUE(mc.setup(p.head, p.tail, m));
  ASSERT_TRUE(mc.generate(p.q, p.t));
  const int nv = 8 * m;
  const int nc = 8 + 5 * (m - 1);
  auto basis = [](int n, int d, double t) {
    if (n < d) return 0.0;
    double f = 1.0;
    for (int k = 0; k < d; ++k) f *= n - k;
    return f * std::pow(t, n - d);
  };
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(nv, nv);
  for (int i = 0; i < m; ++i) {
    for (int k = 4; k < 8; ++k) {
      for (int l = 4; l < 8; ++l) {
        h(8 * i + k, 8 * i + l) =
            2.0 * basis(k, 4, 1) * basis(l, 4, 1) * std::pow(p.t(i), k + l - 7) / (k + l - 7);
      }
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(nc, nv);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(nc);
    int r = 0;
    for (int d = 0; d < 4; ++d, ++r) {
      e(r, d) = basis(d, d, 0);
      f(r) = p.head(axis, d);
    }
    for (int d = 0; d < 4; ++d, ++r) {
      for (int n = 0; n < 8; ++n) e(r, 8 * (m - 1) + n) = basis(n, d, p.t(m - 1));
      f(r) = p.tail(axis, d);
    }
    for (int i = 0; i < m - 1; ++i) {
      for (int n = 0; n < 8; ++n) e(r, 8 * i + n) = basis(n, 0, p.t(i));
      f(r++) = p.q(axis, i);
      for (int d = 0; d < 4; ++d, ++r) {
        for (int n = 0; n < 8; ++n) e(r, 8 * i + n) = basis(n, d, p.t(i));
        e(r, 8 * (i + 1) + d) = -basis(d, d, 0);
      }
    }
    ASSERT_EQ(r, nc);
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nv + nc, nv + nc);
    kkt.topLeftCorner(nv, nv) = h;
    kkt.topRightCorner(nv, nc) = e.transpose();
    kkt.bottomLeftCorner(nc, nv) = e;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nv + nc);
    rhs.tail(nc) = f;
    const Eigen::VectorXd sol = kkt.fullPivLu().solve(rhs);
    for (int n = 0; n < nv; ++n) {
      EXPECT_NEAR(mc.coefficients()(n, axis), sol(n), 1e-6 * std::max(1.0, std::abs(sol(n))))
          << "axis " << axis << " coeff " << n;
    }
  }
}

TEST(Minco, EnergyGradientMatchesFiniteDifferences) {
  check_gradient(CostKind::kEnergy);
}
TEST(Minco, SampledCostGradientMatchesFiniteDifferences) {
  check_gradient(CostKind::kSampled);
}

TEST(Minco, EnergyMatchesQuadrature) {
  const Problem p = make_problem(3, 11);
  MincoS4 mc;
  ASSERT_TRUE(mc.setup(p.head, p.tail, 3));
  ASSERT_TRUE(mc.generate(p.q, p.t));
  double quad = 0.0;  // composite Simpson
  const int n = 2000;
  for (int i = 0; i < 3; ++i) {
    const double h = p.t(i) / n;
    for (int k = 0; k <= n; ++k) {
      const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      quad += w * h / 3.0 * mc.evaluate(i, k * h, 4).squaredNorm();
    }
  }
  EXPECT_NEAR(mc.energy(), quad, 1e-8 * quad);
}

TEST(Minco, RejectsBadInput) {
  MincoS4 mc;
  BoundaryPvaj b = BoundaryPvaj::Zero();
  EXPECT_FALSE(mc.setup(b, b, 0));
  BoundaryPvaj bad = b;
  bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(mc.setup(bad, b, 2));
  ASSERT_TRUE(mc.setup(b, b, 2));
  Eigen::Matrix3Xd q = Eigen::Matrix3Xd::Ones(3, 1);
  EXPECT_FALSE(mc.generate(q, Eigen::Vector2d(1.0, 0.0)));
  EXPECT_FALSE(mc.generate(q, Eigen::Vector2d(1.0, std::numeric_limits<double>::quiet_NaN())));
  EXPECT_FALSE(mc.generate(Eigen::Matrix3Xd::Ones(3, 2), Eigen::Vector2d(1.0, 1.0)));
  q(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(mc.generate(q, Eigen::Vector2d(1.0, 1.0)));
  q(0, 0) = 1.0;
  EXPECT_TRUE(mc.generate(q, Eigen::Vector2d(1.0, 1.0)));
}

TEST(BandedLu, MatchesDenseSolveAndTransposedSolve) {
  const int n = 40, lo = 3, up = 5;
  std::srand(5);
  BandedLu lu;
  lu.resize(n, lo, up);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - lo); j <= std::min(n - 1, i + up); ++j) {
      const double v = (i == j) ? 6.0 + i % 3 : Eigen::MatrixXd::Random(1, 1)(0);
      dense(i, j) = v;
      lu(i, j) = v;
    }
  }
  ASSERT_TRUE(lu.factorize());
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 3);
  Eigen::MatrixXd x = b, xt = b;
  lu.solve(x);
  lu.solve_transposed(xt);
  EXPECT_LT((dense * x - b).norm(), 1e-10);
  EXPECT_LT((dense.transpose() * xt - b).norm(), 1e-10);
  BandedLu singular;
  singular.resize(3, 1, 1);
  EXPECT_FALSE(singular.factorize());
}

TEST(TauMap, InverseDerivativeAndSmoothness) {
  for (double t : {0.01, 0.3, 0.999, 1.0, 1.5, 7.0, 100.0}) {
    EXPECT_NEAR(duration_from_tau(tau_from_duration(t)), t, 1e-12 * std::max(1.0, t));
  }
  const double h = 1e-6;
  for (double tau : {-3.0, -0.5, -1e-3, 1e-3, 0.7, 4.0}) {
    const double fd = (duration_from_tau(tau + h) - duration_from_tau(tau - h)) / (2 * h);
    EXPECT_NEAR(d_duration_d_tau(tau), fd, 1e-7);
    EXPECT_GT(duration_from_tau(tau), 0.0);
  }
  // C^2 at tau = 0: value 1, slope 1, curvature 1 from both sides.
  const double e = 1e-4;
  const double second_left = (d_duration_d_tau(-e) - d_duration_d_tau(-2 * e)) / e;
  const double second_right = (d_duration_d_tau(2 * e) - d_duration_d_tau(e)) / e;
  EXPECT_NEAR(second_left, 1.0, 1e-3);
  EXPECT_NEAR(second_right, 1.0, 1e-3);
  EXPECT_NEAR(d_duration_d_tau(0.0), 1.0, 1e-12);
}
