// SPDX-License-Identifier: BSD-3-Clause
#include "lbfgs/lbfgs.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>

namespace {

using apflight::lbfgs::CostFunction;
using apflight::lbfgs::minimize;
using apflight::lbfgs::Params;
using apflight::lbfgs::Result;
using apflight::lbfgs::Status;
using Eigen::VectorXd;

// Extended Rosenbrock: sum over pairs of 100 (x_{2i+1} - x_{2i}^2)^2 + (1 - x_{2i})^2.
double rosenbrock(const VectorXd& x, VectorXd& g) {
  double f = 0.0;
  g.setZero();
  for (Eigen::Index i = 0; i + 1 < x.size(); i += 2) {
    const double t1 = 1.0 - x(i);
    const double t2 = x(i + 1) - x(i) * x(i);
    f += t1 * t1 + 100.0 * t2 * t2;
    g(i) = -2.0 * t1 - 400.0 * x(i) * t2;
    g(i + 1) = 200.0 * t2;
  }
  return f;
}

VectorXd rosenbrock_start(int n) {
  VectorXd x(n);
  for (int i = 0; i < n; i += 2) {
    x(i) = -1.2;
    x(i + 1) = 1.0;
  }
  return x;
}

Params tight() {
  Params p;
  p.g_epsilon = 1e-10;
  p.delta = 0.0;
  p.past = 0;
  return p;
}

// Validates the hand-written test gradients themselves (central differences).
void expect_gradient_matches(const CostFunction& f, const VectorXd& x, double tol) {
  VectorXd g(x.size()), gp(x.size());
  f(x, g);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    const double fd = (f(xp, gp) - f(xm, gp)) / (2 * h);
    EXPECT_NEAR(g(i), fd, tol * std::max(1.0, std::abs(fd))) << i;
  }
}

TEST(Lbfgs, StatusNamesAreDistinct) {
  std::set<std::string> names;
  for (Status s :
       {Status::kConverged, Status::kStopByPast, Status::kMaxIterations, Status::kLineSearchFailed,
        Status::kNonFiniteValue, Status::kInvalidParameters}) {
    names.insert(apflight::lbfgs::to_string(s));
  }
  EXPECT_EQ(names.size(), 6u);
}

TEST(Lbfgs, Rosenbrock2D) {
  expect_gradient_matches(rosenbrock, rosenbrock_start(2), 1e-6);
  VectorXd x = rosenbrock_start(2);
  const Result r = minimize(x, rosenbrock, tight());
  EXPECT_EQ(r.status, Status::kConverged) << apflight::lbfgs::to_string(r.status);
  EXPECT_LT((x - VectorXd::Ones(2)).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_LT(r.f, 1e-16);
  EXPECT_LT(r.iterations, 100);

  // Default parameters stop earlier (relative-decrease test) but still close to the minimiser.
  x = rosenbrock_start(2);
  const Result d = minimize(x, rosenbrock);
  EXPECT_TRUE(d.status == Status::kConverged || d.status == Status::kStopByPast)
      << apflight::lbfgs::to_string(d.status);
  EXPECT_LT((x - VectorXd::Ones(2)).lpNorm<Eigen::Infinity>(), 1e-2);
}

TEST(Lbfgs, RosenbrockND) {
  for (int n : {10, 100, 1000}) {
    VectorXd x = rosenbrock_start(n);
    int calls = 0;
    const CostFunction counted = [&](const VectorXd& xx, VectorXd& g) {
      ++calls;
      return rosenbrock(xx, g);
    };
    const Result r = minimize(x, counted, tight());
    EXPECT_EQ(r.status, Status::kConverged) << n << " " << apflight::lbfgs::to_string(r.status);
    EXPECT_LT((x - VectorXd::Ones(n)).lpNorm<Eigen::Infinity>(), 1e-7) << n;
    EXPECT_EQ(r.evaluations, calls);
    VectorXd g(n);
    EXPECT_DOUBLE_EQ(r.f, rosenbrock(x, g));
  }
}

// Strictly convex quadratic 0.5 x'Ax - b'x: the result must match the LDLT solution of Ax = b.
TEST(Lbfgs, QuadraticMatchesLinearSolve) {
  std::mt19937 rng(1);
  std::normal_distribution<double> nd(0.0, 1.0);
  const int n = 40;
  Eigen::MatrixXd q(n, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) q(i, k) = nd(rng);
  const Eigen::MatrixXd orth = Eigen::HouseholderQR<Eigen::MatrixXd>(q).householderQ();
  VectorXd eig(n);
  for (int i = 0; i < n; ++i) eig(i) = std::pow(10.0, 3.0 * i / (n - 1));  // cond 1e3
  const Eigen::MatrixXd A = orth * eig.asDiagonal() * orth.transpose();
  VectorXd b(n);
  for (int i = 0; i < n; ++i) b(i) = nd(rng);
  const CostFunction quad = [&](const VectorXd& x, VectorXd& g) {
    g = A * x - b;
    return 0.5 * x.dot(A * x) - b.dot(x);
  };
  const VectorXd exact = A.ldlt().solve(b);
  // With g_epsilon = 1e-6 the stop is certified: |x - x*| <= |g|_2 / lambda_min
  //   <= sqrt(n) g_epsilon max(1, |x|_inf) / lambda_min   (lambda_min = 1).
  Params p;
  p.g_epsilon = 1e-6;
  p.past = 0;
  VectorXd x = VectorXd::Zero(n);
  Result r = minimize(x, quad, p);
  EXPECT_EQ(r.status, Status::kConverged);
  const double bound =
      std::sqrt(double(n)) * p.g_epsilon * std::max(1.0, x.lpNorm<Eigen::Infinity>());
  EXPECT_LE((x - exact).norm(), bound);
  EXPECT_LT((x - exact).norm(), 1e-6);
  EXPECT_NEAR(r.f, -0.5 * b.dot(exact), 1e-10);
  EXPECT_LT(r.iterations, 500);

  // Asked for more than an f-based Armijo test can resolve (g_epsilon = 1e-10), it ends either
  // converged or with a line-search failure at the round-off floor of f, still at the solution.
  x = VectorXd::Zero(n);
  r = minimize(x, quad, tight());
  EXPECT_TRUE(r.status == Status::kConverged || r.status == Status::kLineSearchFailed)
      << apflight::lbfgs::to_string(r.status);
  EXPECT_LT((x - exact).norm(), 1e-6 * (1.0 + exact.norm()));
}

// Nonsmooth, piecewise quadratic functions with the kink through the minimiser x* = 0:
//   max-type: f = max((x - c)'D(x - c), (x + c)'D(x + c)) - c'Dc, c = e_0 (kink x_0 = 0);
//             on the kink f = x'Dx, and f >= x'Dx + 2 d_0 |x_0| everywhere, so 0 is optimal;
//   l1-type:  f = 5 |x_1| + x'Dx (Lewis & Overton's example class).
// BFGS-type methods with a weak-Wolfe search approach the minimiser and stop by a line-search
// failure (or the gradient test) when the kink is resolved to round-off.
void expect_nonsmooth_solve(const CostFunction& f, int n) {
  VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = 0.9 - 0.37 * i;
  Params p;  // the relative-decrease test ends the slow (linearly convergent) nonsmooth tail
  p.g_epsilon = 1e-10;
  p.delta = 1e-12;
  int calls = 0;
  const CostFunction counted = [&](const VectorXd& xx, VectorXd& g) {
    ++calls;
    return f(xx, g);
  };
  const Result r = minimize(x, counted, p);
  EXPECT_TRUE(r.status == Status::kLineSearchFailed || r.status == Status::kConverged ||
              r.status == Status::kStopByPast)
      << apflight::lbfgs::to_string(r.status);
  EXPECT_TRUE(x.allFinite());
  // Observed: |x| ~ 1e-9 (max type), ~3e-5 (l1 type: the kink pairs crowd the memory and the
  // flattest smooth coordinate converges slowly before the relative-decrease stop).
  EXPECT_LT(x.norm(), 1e-4) << x.transpose();
  EXPECT_LT(r.f, 1e-8);
  EXPECT_GE(r.f, -1e-15);  // 0 is the global minimum
  VectorXd g(n);
  EXPECT_DOUBLE_EQ(r.f, f(x, g));
  EXPECT_EQ(r.evaluations, calls);
  ::testing::Test::RecordProperty("iterations", r.iterations);
}

TEST(Lbfgs, NonsmoothPiecewiseQuadraticTerminatesNearMinimiser) {
  const int n = 6;
  VectorXd dg(n);
  dg << 1.0, 3.0, 0.5, 10.0, 2.0, 0.2;
  VectorXd c = VectorXd::Zero(n);
  c(0) = 1.0;
  const CostFunction max_type = [&](const VectorXd& x, VectorXd& g) {
    const VectorXd e1 = x - c, e2 = x + c;
    const double q1 = e1.dot(dg.asDiagonal() * e1), q2 = e2.dot(dg.asDiagonal() * e2);
    g = 2.0 * (dg.asDiagonal() * (q1 >= q2 ? e1 : e2));
    return std::max(q1, q2) - c.dot(dg.asDiagonal() * c);
  };
  const CostFunction l1_type = [&](const VectorXd& x, VectorXd& g) {
    g = 2.0 * (dg.asDiagonal() * x);
    g(1) += x(1) > 0 ? 5.0 : (x(1) < 0 ? -5.0 : 0.0);
    return 5.0 * std::abs(x(1)) + x.dot(dg.asDiagonal() * x);
  };
  expect_nonsmooth_solve(max_type, n);
  expect_nonsmooth_solve(l1_type, n);
}

// NaN beyond radius 3; the minimiser c (|c| = 2.5) lies near the edge and the doubling phase
// of the line search overshoots into the NaN region.
TEST(Lbfgs, NanRegionIsTreatedAsTooLongStep) {
  const int n = 4;
  VectorXd c(n);
  c << 1.5, -1.5, 1.0, 0.7;
  c *= 2.5 / c.norm();
  int nan_calls = 0;
  const CostFunction f = [&](const VectorXd& x, VectorXd& g) {
    if (x.norm() > 3.0) {
      ++nan_calls;
      g.setConstant(std::numeric_limits<double>::quiet_NaN());
      return std::numeric_limits<double>::quiet_NaN();
    }
    // Smoothed |x - c|: slope ~1 until 0.1 from c, so the line search keeps doubling.
    const double r = std::sqrt(0.01 + (x - c).squaredNorm());
    g = (x - c) / r;
    return r;
  };
  VectorXd x = -c;
  const Result r = minimize(x, f, tight());
  EXPECT_EQ(r.status, Status::kConverged) << apflight::lbfgs::to_string(r.status);
  EXPECT_TRUE(x.allFinite());
  EXPECT_LT((x - c).norm(), 1e-8);
  EXPECT_GT(nan_calls, 0);  // the NaN region was actually hit
}

TEST(Lbfgs, NanAtStartFailsImmediately) {
  const CostFunction f = [](const VectorXd& x, VectorXd& g) {
    g = x;
    return std::numeric_limits<double>::infinity();
  };
  VectorXd x = VectorXd::Constant(3, 1.0);
  const Result r = minimize(x, f);
  EXPECT_EQ(r.status, Status::kNonFiniteValue);
  EXPECT_EQ(r.evaluations, 1);
  EXPECT_EQ(x, VectorXd::Constant(3, 1.0));

  const CostFunction nan_grad = [](const VectorXd& xx, VectorXd& g) {
    g.setConstant(std::nan(""));
    return xx.squaredNorm();
  };
  x = VectorXd::Constant(3, 1.0);
  EXPECT_EQ(minimize(x, nan_grad).status, Status::kNonFiniteValue);
}

TEST(Lbfgs, NanEverywhereButTheStartDoesNotHang) {
  const VectorXd start = VectorXd::Constant(2, 1.0);
  const CostFunction f = [&](const VectorXd& x, VectorXd& g) {
    g = 2.0 * x;
    if ((x - start).norm() > 0.0) return std::numeric_limits<double>::quiet_NaN();
    return x.squaredNorm();
  };
  VectorXd x = start;
  Params p;
  const Result r = minimize(x, f, p);
  EXPECT_EQ(r.status, Status::kNonFiniteValue);
  EXPECT_EQ(x, start);
  EXPECT_TRUE(std::isfinite(r.f));
  EXPECT_LE(r.evaluations, 1 + p.max_linesearch);
}

TEST(Lbfgs, UnboundedBelowStopsBounded) {
  const CostFunction f = [](const VectorXd& x, VectorXd& g) {
    g.setConstant(-1.0);
    return -x.sum();
  };
  VectorXd x = VectorXd::Zero(3);
  Params p;
  const Result r = minimize(x, f, p);
  EXPECT_TRUE(r.status == Status::kLineSearchFailed || r.status == Status::kMaxIterations)
      << apflight::lbfgs::to_string(r.status);
  EXPECT_TRUE(x.allFinite());
  EXPECT_LE(r.evaluations, 1 + p.max_iterations * p.max_linesearch);
}

TEST(Lbfgs, StopCriteria) {
  VectorXd x = rosenbrock_start(2);
  Params p = tight();
  p.max_iterations = 3;
  Result r = minimize(x, rosenbrock, p);
  EXPECT_EQ(r.status, Status::kMaxIterations);
  EXPECT_EQ(r.iterations, 3);

  x = rosenbrock_start(2);
  p = Params{};
  p.delta = 0.5;  // demands halving of f every 3 iterations: trips on Rosenbrock's valley
  r = minimize(x, rosenbrock, p);
  EXPECT_EQ(r.status, Status::kStopByPast);
  EXPECT_GE(r.iterations, p.past);

  // Already at the minimiser: converged without a step.
  x = VectorXd::Ones(2);
  r = minimize(x, rosenbrock);
  EXPECT_EQ(r.status, Status::kConverged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.evaluations, 1);
}

// A cost whose value carries round-off-sized noise (relative 1e-13, a deterministic function of
// x) and an exact gradient, like a long sum evaluated in another order: near the minimiser the
// decrease the Armijo test asks for is smaller than the noise. The approximate Wolfe test must
// still reach the tolerance; with it disabled (f_roundoff_rel = 0) the line search fails first.
TEST(Lbfgs, ConvergesWhenTheCostValueIsOnlyAccurateToRoundOff) {
  const int n = 20;
  VectorXd scale(n);
  for (int i = 0; i < n; ++i) scale(i) = std::pow(10.0, 3.0 * i / (n - 1));
  const CostFunction noisy = [&](const VectorXd& x, VectorXd& g) {
    g = scale.cwiseProduct(x - VectorXd::Ones(n));
    const double f = 10.0 + 0.5 * (x - VectorXd::Ones(n)).dot(g);
    const double h = std::sin(1e7 * x.sum()) * 1e-13;  // in [-1e-13, 1e-13], fixed per x
    return f * (1.0 + h);
  };
  Params p;
  p.g_epsilon = 1e-9;
  p.past = 0;
  VectorXd x = VectorXd::Zero(n);
  const Result r = minimize(x, noisy, p);
  EXPECT_EQ(r.status, Status::kConverged) << apflight::lbfgs::to_string(r.status);
  EXPECT_LT((x - VectorXd::Ones(n)).lpNorm<Eigen::Infinity>(), 1e-8);

  p.f_roundoff_rel = 0.0;
  x = VectorXd::Zero(n);
  EXPECT_EQ(minimize(x, noisy, p).status, Status::kLineSearchFailed);
}

TEST(Lbfgs, InvalidParameters) {
  auto check = [](const Params& p) {
    VectorXd x = VectorXd::Constant(2, 0.5);
    int calls = 0;
    const CostFunction f = [&](const VectorXd& xx, VectorXd& g) {
      ++calls;
      return rosenbrock(xx, g);
    };
    const Result r = minimize(x, f, p);
    EXPECT_EQ(r.status, Status::kInvalidParameters);
    EXPECT_EQ(calls, 0);
    EXPECT_EQ(x, VectorXd::Constant(2, 0.5));
  };
  Params p;
  p.mem_size = 0;
  check(p);
  p = Params{};
  p.g_epsilon = -1.0;
  check(p);
  p = Params{};
  p.past = -1;
  check(p);
  p = Params{};
  p.delta = std::nan("");
  check(p);
  p = Params{};
  p.f_roundoff_rel = 1.0;
  check(p);
  p = Params{};
  p.max_iterations = 0;
  check(p);
  p = Params{};
  p.max_linesearch = 0;
  check(p);
  p = Params{};
  p.min_step = 0.0;
  check(p);
  p = Params{};
  p.max_step = p.min_step;
  check(p);
  p = Params{};
  p.f_dec_coeff = 0.95;  // >= c2
  check(p);
  p = Params{};
  p.s_curv_coeff = 1.0;
  check(p);
  p = Params{};
  p.cautious_factor = -1.0;
  check(p);
  p = Params{};
  p.machine_prec = 0.0;
  check(p);
  EXPECT_TRUE(apflight::lbfgs::is_valid(Params{}));

  VectorXd empty;
  EXPECT_EQ(minimize(empty, rosenbrock).status, Status::kInvalidParameters);
  VectorXd bad = VectorXd::Constant(2, std::nan(""));
  EXPECT_EQ(minimize(bad, rosenbrock).status, Status::kInvalidParameters);
}

}  // namespace
