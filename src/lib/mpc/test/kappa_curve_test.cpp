// SPDX-License-Identifier: BSD-3-Clause
#include "mpc/kappa_curve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace apflight::mpc {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Grid of 2.5 deg from -30 deg; point i at -28.75 + 2.5 i deg.
KappaCurve grid(int n) {
  KappaCurve c;
  c.alpha_min_rad = -30.0 * kDeg;
  c.step_rad = 2.5 * kDeg;
  c.num_points = n;
  return c;
}

double centre_rad(const KappaCurve& c, int i) {
  return c.alpha_min_rad + (i + 0.5) * c.step_rad;
}

TEST(KappaCurve, InterpolatesBetweenValidPoints) {
  KappaCurve c = grid(60);
  for (int i = 0; i < 60; ++i) {
    c.kappa_per_m_rad[i] = -0.3 + 0.004 * i;
    c.valid[i] = true;
  }
  EXPECT_NEAR(kappa_at(c, centre_rad(c, 10), -1.0), -0.26, 1e-12);
  EXPECT_NEAR(kappa_at(c, 0.5 * (centre_rad(c, 10) + centre_rad(c, 11)), -1.0), -0.258, 1e-12);
  // Below the first centre and above the last one the end points hold, outside the grid the
  // fallback.
  EXPECT_NEAR(kappa_at(c, -29.5 * kDeg, -1.0), -0.3, 1e-12);
  EXPECT_NEAR(kappa_at(c, 119.5 * kDeg, -1.0), -0.3 + 0.004 * 59, 1e-12);
  EXPECT_EQ(kappa_at(c, -31.0 * kDeg, -1.0), -1.0);
  EXPECT_EQ(kappa_at(c, 121.0 * kDeg, -1.0), -1.0);
}

TEST(KappaCurve, InvalidPointsAndMalformedCurvesGiveTheFallback) {
  KappaCurve c = grid(60);
  c.kappa_per_m_rad[20] = -0.2;
  c.valid[20] = true;
  c.kappa_per_m_rad[21] = -0.1;  // not valid: ignored
  EXPECT_EQ(kappa_at(c, 0.5 * (centre_rad(c, 20) + centre_rad(c, 21)), -1.0), -0.2);
  EXPECT_EQ(kappa_at(c, centre_rad(c, 30), -1.0), -1.0);
  c.kappa_per_m_rad[20] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(kappa_at(c, centre_rad(c, 20), -1.0), -1.0);
  c.kappa_per_m_rad[20] = -0.2;
  EXPECT_EQ(kappa_at(c, std::nan(""), -1.0), -1.0);
  KappaCurve bad = c;
  bad.num_points = KappaCurve::kMaxPoints + 1;
  EXPECT_EQ(kappa_at(bad, centre_rad(c, 20), -1.0), -1.0);
  bad = c;
  bad.step_rad = 0.0;
  EXPECT_EQ(kappa_at(bad, centre_rad(c, 20), -1.0), -1.0);
  bad = c;
  bad.alpha_min_rad = std::numeric_limits<double>::infinity();
  EXPECT_EQ(kappa_at(bad, centre_rad(c, 20), -1.0), -1.0);
  EXPECT_EQ(kappa_at(KappaCurve{}, 0.1, -1.0), -1.0);
}

TEST(KappaCurve, ExtendsTheNearestLearntSlopeBeyondTheFlownRange) {
  KappaCurve c = grid(60);
  // Learnt only at points 20..22 (a stall break) and 30.
  c.kappa_per_m_rad[20] = -0.25;
  c.kappa_per_m_rad[21] = -0.15;
  c.kappa_per_m_rad[22] = -0.05;
  c.kappa_per_m_rad[30] = -0.03;
  c.valid[20] = c.valid[21] = c.valid[22] = c.valid[30] = true;
  extend_to_nearest(&c);
  for (int i = 0; i < 60; ++i) EXPECT_TRUE(c.valid[i]) << i;
  EXPECT_EQ(c.kappa_per_m_rad[0], -0.25);   // below the flown range: the lowest learnt slope
  EXPECT_EQ(c.kappa_per_m_rad[21], -0.15);  // learnt points are kept
  EXPECT_EQ(c.kappa_per_m_rad[25], -0.05);  // nearer to 22 than to 30
  EXPECT_EQ(c.kappa_per_m_rad[26], -0.05);  // a tie goes to the lower one
  EXPECT_EQ(c.kappa_per_m_rad[27], -0.03);
  EXPECT_EQ(c.kappa_per_m_rad[59], -0.03);  // above: the highest learnt slope
}

TEST(KappaCurve, ExtendingACurveWithNothingLearntLeavesItInvalid) {
  KappaCurve c = grid(60);
  extend_to_nearest(&c);
  for (int i = 0; i < 60; ++i) EXPECT_FALSE(c.valid[i]);
  EXPECT_EQ(kappa_at(c, 0.2, -0.1), -0.1);
  KappaCurve bad = grid(-3);  // malformed count: nothing touched, no out-of-range access
  extend_to_nearest(&bad);
  EXPECT_EQ(kappa_at(bad, 0.2, -0.1), -0.1);
}

}  // namespace
}  // namespace apflight::mpc
