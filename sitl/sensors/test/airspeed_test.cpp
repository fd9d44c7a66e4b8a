// SPDX-License-Identifier: BSD-3-Clause
// Pitot airspeed model: the Bernoulli conversion, noise, lag and the three faults.
#include <gtest/gtest.h>

#include <cmath>

#include "sensors/airspeed.hpp"

namespace apflight::sitl::sensors {
namespace {

AirspeedParams quiet() {
  AirspeedParams p;
  p.noise_pa = 0.0;
  p.offset_pa = 0.0;
  p.lag_time_constant_s = 0.0;
  return p;
}

TEST(AirspeedSensor, IdealSensorReadsTheAirVelocityAlongItsAxis) {
  AirspeedSensor s(quiet());
  const auto a = s.update(0, 12.0, AirspeedFault::kNone);
  ASSERT_TRUE(a.has_value());
  EXPECT_NEAR(a->differential_pressure_pa, 0.5 * 1.225 * 144.0, 1e-9);  // 88.2 Pa
  EXPECT_NEAR(a->indicated_airspeed_mps, 12.0, 1e-12);
  const auto b = s.update(20000, -5.0, AirspeedFault::kNone);  // reverse flow: negative
  ASSERT_TRUE(b.has_value());
  EXPECT_NEAR(b->indicated_airspeed_mps, -5.0, 1e-12);
  EXPECT_FALSE(s.update(25000, 5.0, AirspeedFault::kNone).has_value());  // 50 Hz
}

TEST(AirspeedSensor, NoiseAndOffsetAsConfigured) {
  AirspeedParams p;
  p.lag_time_constant_s = 0.0;
  AirspeedSensor s(p);
  double sum = 0.0, sum_sq = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double dp = s.update(i * 20000ull, 10.0, AirspeedFault::kNone)->differential_pressure_pa -
                      0.5 * 1.225 * 100.0;
    sum += dp;
    sum_sq += dp * dp;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, p.offset_pa, 0.05);
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), p.noise_pa, 0.05);
}

TEST(AirspeedSensor, TubingLagIsFirstOrder) {
  AirspeedParams p = quiet();
  p.lag_time_constant_s = 0.1;
  AirspeedSensor s(p);
  s.update(0, 0.0, AirspeedFault::kNone);
  // A step to 10 m/s: after one time constant (5 samples at 50 Hz) 63 % of the pressure.
  AirspeedSample a;
  for (int i = 1; i <= 5; ++i) a = *s.update(i * 20000ull, 10.0, AirspeedFault::kNone);
  EXPECT_NEAR(a.differential_pressure_pa, (1.0 - std::exp(-1.0)) * 61.25, 1e-9);
}

TEST(AirspeedSensor, Faults) {
  AirspeedSensor s(quiet());
  s.update(0, 12.0, AirspeedFault::kNone);
  EXPECT_NEAR(s.update(20000, 8.0, AirspeedFault::kStuck)->indicated_airspeed_mps, 12.0, 1e-12);
  EXPECT_NEAR(s.update(40000, 15.0, AirspeedFault::kStuck)->indicated_airspeed_mps, 12.0, 1e-12);
  EXPECT_NEAR(s.update(60000, 15.0, AirspeedFault::kBlocked)->indicated_airspeed_mps, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(s.update(80000, 15.0, AirspeedFault::kNotFinite)->indicated_airspeed_mps));
  EXPECT_NEAR(s.update(100000, 15.0, AirspeedFault::kNone)->indicated_airspeed_mps, 15.0, 1e-12);
}

TEST(AirspeedSensor, InvalidParametersFallBackToDefaults) {
  AirspeedParams p;
  p.air_density_kgpm3 = -1.0;
  EXPECT_NE(airspeed_params_error(p), nullptr);
  AirspeedSensor s(p);
  const auto a = s.update(0, std::nan(""), AirspeedFault::kNone);
  ASSERT_TRUE(a.has_value());
  EXPECT_TRUE(std::isfinite(a->indicated_airspeed_mps));
}

}  // namespace
}  // namespace apflight::sitl::sensors
