// SPDX-License-Identifier: BSD-3-Clause
#include "aero/bspline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace {

using apflight::aero::ClampedCubicBSpline;
constexpr double kPi = std::numbers::pi;

// Textbook recursive Cox-de Boor (0/0 := 0), independent of the library's triangular scheme.
double naive_basis(const std::vector<double>& t, int i, int p, double x) {
  if (p == 0) return (t[i] <= x && x < t[i + 1]) ? 1.0 : 0.0;
  double value = 0.0;
  if (t[i + p] > t[i]) value += (x - t[i]) / (t[i + p] - t[i]) * naive_basis(t, i, p - 1, x);
  if (t[i + p + 1] > t[i + 1]) {
    value += (t[i + p + 1] - x) / (t[i + p + 1] - t[i + 1]) * naive_basis(t, i + 1, p - 1, x);
  }
  return value;
}
double naive_spline(const std::vector<double>& t, const std::vector<double>& c, double x) {
  double s = 0.0;
  for (int i = 0; i < static_cast<int>(c.size()); ++i) s += c[i] * naive_basis(t, i, 3, x);
  return s;
}

// The cz knot vector of ma_bspline.yaml (non-uniform, 32 knots).
std::vector<double> ma_knots() {
  const double d = kPi / 180.0;
  std::vector<double> t(4, -kPi);
  for (double deg :
       {-155.0, -150.0, -130.0, -80.0, -60.0, -40.0, -20.0, -5.0,  0.0,   10.0,  12.0,  16.0,
        20.0,   25.0,   30.0,   40.0,  60.0,  80.0,  100.0, 130.0, 150.0, 152.0, 154.0, 170.0}) {
    t.push_back(deg * d);
  }
  t.insert(t.end(), 4, kPi);
  return t;
}

TEST(ClampedCubicBSpline, MatchesRecursiveCoxDeBoor) {
  const std::vector<double> t = ma_knots();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coef(-2.0, 2.0);
  std::vector<double> c(t.size() - 4);
  for (double& v : c) v = coef(rng);
  const auto s = ClampedCubicBSpline::create(t, c, nullptr);
  ASSERT_TRUE(s.has_value());
  for (int k = 0; k < 2000; ++k) {
    const double x = -kPi + (2.0 * kPi) * k / 2000.0;  // [-pi, pi)
    EXPECT_NEAR(s->evaluate(x), naive_spline(t, c, x), 1e-13) << "x=" << x;
  }
  for (double knot : t) {  // exactly at the knots (span choice matters there)
    if (knot < kPi) {
      EXPECT_NEAR(s->evaluate(knot), naive_spline(t, c, knot), 1e-13);
    }
  }
}

TEST(ClampedCubicBSpline, PartitionOfUnityLinearPrecisionAndEndInterpolation) {
  const std::vector<double> t = ma_knots();
  const std::size_t n = t.size() - 4;
  // Greville abscissae g_i = (t_{i+1} + t_{i+2} + t_{i+3}) / 3 reproduce s(x) = x exactly.
  std::vector<double> ones(n, 1.0), greville(n);
  for (std::size_t i = 0; i < n; ++i) greville[i] = (t[i + 1] + t[i + 2] + t[i + 3]) / 3.0;
  const auto unity = ClampedCubicBSpline::create(t, ones, nullptr);
  const auto linear = ClampedCubicBSpline::create(t, greville, nullptr);
  ASSERT_TRUE(unity && linear);
  for (int k = 0; k <= 1000; ++k) {
    const double x = -kPi + (2.0 * kPi) * k / 1000.0;  // includes both ends
    EXPECT_NEAR(unity->evaluate(x), 1.0, 1e-14);
    EXPECT_NEAR(linear->evaluate(x), x, 1e-13);
  }
  std::vector<double> c;
  for (std::size_t i = 0; i < n; ++i) c.push_back(i == 0 ? 0.75 : (i + 1 == n ? -1.25 : 0.0));
  const auto ends = ClampedCubicBSpline::create(t, c, nullptr);
  EXPECT_DOUBLE_EQ(ends->evaluate(-kPi), 0.75);
  EXPECT_DOUBLE_EQ(ends->evaluate(kPi), -1.25);
  // Outside the domain and non-finite: clamped, never NaN.
  EXPECT_DOUBLE_EQ(ends->evaluate(-10.0), 0.75);
  EXPECT_DOUBLE_EQ(ends->evaluate(10.0), -1.25);
  EXPECT_DOUBLE_EQ(ends->evaluate(std::nan("")), 0.75);
}

TEST(ClampedCubicBSpline, SingleSpanIsBernsteinCubic) {
  // Knots [0,0,0,0,1,1,1,1]: N_i are the Bernstein polynomials; coefficients 0,0,0,1 give x^3.
  const auto s = ClampedCubicBSpline::create({0, 0, 0, 0, 1, 1, 1, 1}, {0, 0, 0, 1}, nullptr);
  ASSERT_TRUE(s);
  for (double x : {0.0, 0.2, 0.5, 0.9, 1.0}) EXPECT_NEAR(s->evaluate(x), x * x * x, 1e-15);
}

TEST(ClampedCubicBSpline, RejectsBadInput) {
  std::string error;
  const std::vector<double> good = {0, 0, 0, 0, 0.5, 1, 1, 1, 1};
  EXPECT_TRUE(ClampedCubicBSpline::create(good, {1, 2, 3, 4, 5}, &error));
  EXPECT_FALSE(ClampedCubicBSpline::create(good, {1, 2, 3, 4}, &error));
  EXPECT_NE(error.find("expected 5"), std::string::npos) << error;
  EXPECT_FALSE(
      ClampedCubicBSpline::create({0, 0, 0, 0, 0.7, 0.5, 1, 1, 1}, {1, 2, 3, 4, 5}, &error));
  EXPECT_NE(error.find("decrease"), std::string::npos) << error;
  EXPECT_FALSE(
      ClampedCubicBSpline::create({0, 0, 0, 0.1, 0.5, 1, 1, 1, 1}, {1, 2, 3, 4, 5}, &error));
  EXPECT_NE(error.find("clamped"), std::string::npos) << error;
  EXPECT_FALSE(ClampedCubicBSpline::create({0, 0, 0, 0, 0, 1, 1, 1, 1}, {1, 2, 3, 4, 5}, &error));
  EXPECT_NE(error.find("more than 4"), std::string::npos) << error;
  EXPECT_FALSE(ClampedCubicBSpline::create(good, {1, 2, std::nan(""), 4, 5}, &error));
  EXPECT_NE(error.find("non-finite"), std::string::npos) << error;
  EXPECT_FALSE(ClampedCubicBSpline::create({0, 0, 0, 0, 0, 0, 0, 0}, {1, 2, 3, 4}, &error));
  EXPECT_FALSE(ClampedCubicBSpline::create({0, 0, 0, 1, 1, 1}, {1, 2}, &error));
}

}  // namespace
