// SPDX-License-Identifier: BSD-3-Clause
#include "motor/motor_curve.hpp"

#include <gtest/gtest.h>

#include <limits>

using apflight::motor::MotorCurve;

TEST(MotorCurve, EndPointsAndMonotone) {
  const MotorCurve c{12.0, 0.7};
  EXPECT_DOUBLE_EQ(c.thrust_from_throttle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(c.thrust_from_throttle(1.0), 12.0);
  // hand value: 12 * (0.7 * 0.25 + 0.3 * 0.5) = 3.9
  EXPECT_NEAR(c.thrust_from_throttle(0.5), 3.9, 1e-12);
  double last = -1.0;
  for (int i = 0; i <= 100; ++i) {
    const double f = c.thrust_from_throttle(i / 100.0);
    EXPECT_GT(f, last);
    last = f;
  }
}

TEST(MotorCurve, InverseRoundTrip) {
  for (double k : {0.0, 0.3, 0.7, 1.0}) {
    const MotorCurve c{10.0, k};
    for (int i = 0; i <= 50; ++i) {
      const double t = i / 50.0;
      EXPECT_NEAR(c.throttle_from_thrust(c.thrust_from_throttle(t)), t, 1e-9) << "k=" << k;
    }
  }
}

TEST(MotorCurve, BadInputIsSafe) {
  const MotorCurve c{};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(c.throttle_from_thrust(nan), 0.0);
  EXPECT_EQ(c.throttle_from_thrust(-3.0), 0.0);
  EXPECT_EQ(c.throttle_from_thrust(inf), 0.0);
  EXPECT_EQ(c.throttle_from_thrust(1e9), 1.0);
  EXPECT_EQ(c.thrust_from_throttle(nan), 0.0);
  EXPECT_EQ(c.thrust_from_throttle(2.0), 12.0);
}
