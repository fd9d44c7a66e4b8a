// SPDX-License-Identifier: BSD-3-Clause
#include "dshot/motor_output.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "dshot/dshot_frame.hpp"

using namespace apflight::dshot;

TEST(MotorOutput, DisarmedIsAlwaysStop) {
  MotorOutput mo;
  const auto r = mo.update({6.0, 12.0, std::numeric_limits<double>::quiet_NaN(), -3.0}, false);
  for (int i = 0; i < kNumMotors; ++i) {
    EXPECT_EQ(r.values[i], 0);
    EXPECT_EQ(r.frames[i], 0x0000);
    EXPECT_EQ(r.throttle[i], 0.0);
  }
  EXPECT_FALSE(r.armed);
}

TEST(MotorOutput, ThrustToFrameMatchesCurveInverse) {
  MotorOutput mo;
  const auto& curve = mo.config().curve;
  // 3.9 N is throttle 0.5 on the default curve (12 N, k = 0.7): value 1048
  const auto r = mo.update({3.9, 0.0, 12.0, 6.0}, true);
  EXPECT_EQ(r.values[0], 1048);
  EXPECT_EQ(r.frames[0], encode_frame(1048, false));
  EXPECT_EQ(r.values[1], 148);  // idle 0.05 -> 48 + round(99.95)
  EXPECT_EQ(r.values[2], 2047);
  const double t = curve.throttle_from_thrust(6.0);
  EXPECT_EQ(r.values[3], 48 + std::lround(t * 1999.0));
  EXPECT_EQ(r.nonfinite_count, 0u);
  EXPECT_EQ(r.out_of_range_count, 0u);
  // the plant-side decode recovers the thrust to within one DShot step
  for (int i = 0; i < kNumMotors; ++i) {
    const auto d = decode_frame(r.frames[i]);
    ASSERT_TRUE(d);
    const double f = curve.thrust_from_throttle(value_to_throttle(d->value));
    const double demanded =
        std::max(curve.thrust_from_throttle(0.05), std::array{3.9, 0.0, 12.0, 6.0}[i]);
    EXPECT_NEAR(f, demanded, 12.0 * 2.0 / 1999.0);
  }
}

TEST(MotorOutput, BadValuesAreClampedCountedAndReported) {
  MotorOutput mo;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto r = mo.update({nan, inf, 50.0, -1.0}, true);
  EXPECT_EQ(r.values[0], 148);  // idle
  EXPECT_EQ(r.values[1], 148);
  EXPECT_EQ(r.values[2], 2047);
  EXPECT_EQ(r.values[3], 148);
  for (bool s : r.sanitised) EXPECT_TRUE(s);
  EXPECT_EQ(r.nonfinite_count, 2u);
  EXPECT_EQ(r.out_of_range_count, 2u);
  r = mo.update({1.0, 1.0, 1.0, 12.0 + 1e-12}, true);  // rounding at the limit is fine
  for (bool s : r.sanitised) EXPECT_FALSE(s);
  EXPECT_EQ(r.nonfinite_count, 2u);  // cumulative
  r = mo.update({nan, 1.0, 1.0, 1.0}, true);
  EXPECT_EQ(r.nonfinite_count, 3u);
}

// A motor whose maximum thrust is not a float: the mixer's demand at that maximum reaches the
// output through the float32 motor_thrust topic, rounded up by up to half an ulp. That is the
// limit, not a demand beyond it; a demand a thousandth above it still is.
TEST(MotorOutput, ADemandAtTheLimitRoundedToFloatIsNotOutOfRange) {
  MotorOutputConfig c;
  c.curve.max_thrust_n = 7.7210621414972662;  // float(max) = max + 4.2e-8
  const double as_sent = static_cast<double>(static_cast<float>(c.curve.max_thrust_n));
  ASSERT_GT(as_sent, c.curve.max_thrust_n);
  MotorOutput mo;
  ASSERT_TRUE(mo.configure(c));
  auto r = mo.update({as_sent, as_sent, 1.0, 1.0}, true);
  EXPECT_EQ(r.out_of_range_count, 0u);
  EXPECT_EQ(r.values[0], 2047);
  r = mo.update({c.curve.max_thrust_n * 1.001, 1.0, 1.0, 1.0}, true);
  EXPECT_EQ(r.out_of_range_count, 1u);
  EXPECT_TRUE(r.sanitised[0]);
}

TEST(MotorOutput, PropertyEveryFrameIsValidAndInRange) {
  MotorOutput mo;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             1e308,
                             -1e308,
                             0.0};
  for (int k = 0; k < 5000; ++k) {
    std::array<double, kNumMotors> f{};
    for (double& x : f) x = (rng() % 4 == 0) ? specials[rng() % 6] : u(rng);
    const bool armed = rng() % 5 != 0;
    const auto r = mo.update(f, armed);
    for (int i = 0; i < kNumMotors; ++i) {
      const auto d = decode_frame(r.frames[i]);
      ASSERT_TRUE(d);
      if (armed) {
        ASSERT_GE(d->value, 148);
        ASSERT_LE(d->value, 2047);
      } else {
        ASSERT_EQ(d->value, 0);
      }
    }
  }
}

TEST(MotorOutput, RejectsBadConfiguration) {
  MotorOutput mo;
  MotorOutputConfig c;
  c.curve.max_thrust_n = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(mo.configure(c));
  c = MotorOutputConfig{};
  c.idle_throttle = 0.9;
  EXPECT_FALSE(mo.configure(c));
  c = MotorOutputConfig{};
  c.request_telemetry = true;
  ASSERT_TRUE(mo.configure(c));
  EXPECT_TRUE(decode_frame(mo.update({1, 1, 1, 1}, true).frames[0])->telemetry);
}
