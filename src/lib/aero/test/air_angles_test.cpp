// SPDX-License-Identifier: BSD-3-Clause
#include "aero/air_angles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace {

using apflight::aero::air_angles;
using apflight::aero::air_flow;
using apflight::aero::air_velocity_b;
using apflight::aero::kMaxAirspeedMps;
using apflight::aero::sanitize_air_velocity;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

TEST(AirAngles, HandValues) {
  auto a = air_angles(Vector3d(10, 0, 0));
  EXPECT_DOUBLE_EQ(a.airspeed_mps, 10.0);
  EXPECT_DOUBLE_EQ(a.alpha_rad, 0.0);
  EXPECT_DOUBLE_EQ(a.beta_rad, 0.0);
  a = air_angles(Vector3d(2, 0, 2));  // belly-side flow: alpha = +45 deg
  EXPECT_NEAR(a.alpha_rad, kPi / 4, 1e-15);
  a = air_angles(Vector3d(-5, 0, 0));  // flow from behind
  EXPECT_NEAR(a.alpha_rad, kPi, 1e-15);
  a = air_angles(Vector3d(0, 0, -3));  // hover climb: air from the back side
  EXPECT_NEAR(a.alpha_rad, -kPi / 2, 1e-15);
  a = air_angles(Vector3d(3, 4, 0));  // V = 5, beta = asin(4/5)
  EXPECT_DOUBLE_EQ(a.airspeed_mps, 5.0);
  EXPECT_NEAR(a.beta_rad, std::asin(0.8), 1e-15);
  a = air_angles(Vector3d(0, -2, 0));  // pure sideslip: alpha = atan2(0, 0) = 0
  EXPECT_DOUBLE_EQ(a.alpha_rad, 0.0);
  EXPECT_NEAR(a.beta_rad, -kPi / 2, 1e-15);
}

TEST(AirAngles, ZeroBelowMinimumAirspeed) {
  const auto a = air_angles(Vector3d(0.0, 0.3, -0.3));  // V = 0.424 < 0.5
  EXPECT_NEAR(a.airspeed_mps, std::sqrt(0.18), 1e-15);
  EXPECT_EQ(a.alpha_rad, 0.0);
  EXPECT_EQ(a.beta_rad, 0.0);
  const auto f = air_flow(Vector3d(0.0, 0.3, -0.3));
  EXPECT_EQ(f.sin_alpha, 0.0);
  EXPECT_EQ(f.cos_alpha, 1.0);
  EXPECT_EQ(f.sin_beta, 0.0);
  EXPECT_EQ(f.cos_beta, 1.0);
}

TEST(AirAngles, RoundTripAndTrigMatchLibm) {
  for (double alpha = -3.1; alpha <= 3.1; alpha += 0.31) {
    for (double beta = -1.5; beta <= 1.5; beta += 0.25) {
      const Vector3d v = air_velocity_b(7.0, alpha, beta);
      const auto f = air_flow(v);
      EXPECT_NEAR(f.angles.airspeed_mps, 7.0, 1e-13);
      EXPECT_NEAR(f.angles.alpha_rad, alpha, 1e-13);
      EXPECT_NEAR(f.angles.beta_rad, beta, 1e-12);
      EXPECT_NEAR(f.sin_alpha, std::sin(alpha), 1e-14);
      EXPECT_NEAR(f.cos_alpha, std::cos(alpha), 1e-14);
      EXPECT_NEAR(f.sin_beta, std::sin(beta), 1e-14);
      EXPECT_NEAR(f.cos_beta, std::cos(beta), 1e-14);
    }
  }
}

TEST(AirAngles, SanitizeRejectsNonFiniteAndSaturatesHuge) {
  Vector3d out;
  EXPECT_FALSE(sanitize_air_velocity(Vector3d(std::nan(""), 0, 0), &out));
  EXPECT_FALSE(
      sanitize_air_velocity(Vector3d(0, -std::numeric_limits<double>::infinity(), 0), &out));
  ASSERT_TRUE(sanitize_air_velocity(Vector3d(3, 4, 0), &out));
  EXPECT_EQ(out, Vector3d(3, 4, 0));
  // 900 * sqrt(2) > 1000 although every component is below the limit.
  ASSERT_TRUE(sanitize_air_velocity(Vector3d(900, 0, 900), &out));
  EXPECT_NEAR(out.norm(), kMaxAirspeedMps, 1e-9);
  EXPECT_NEAR(out.x(), out.z(), 1e-12);
  ASSERT_TRUE(sanitize_air_velocity(Vector3d(1e300, -2e300, 1e300), &out));
  EXPECT_TRUE(out.allFinite());
  EXPECT_NEAR(out.norm(), kMaxAirspeedMps, 1e-9);
  EXPECT_NEAR(out.y(), -2.0 * out.x(), 1e-9);
}

}  // namespace
