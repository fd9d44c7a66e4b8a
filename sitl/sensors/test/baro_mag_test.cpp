// SPDX-License-Identifier: BSD-3-Clause
// Barometer and magnetometer models.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

#include "sensors/barometer.hpp"
#include "sensors/magnetometer.hpp"
#include "sensors/sensor_noise.hpp"

namespace apflight::sitl::sensors {
namespace {

double sample_std(const std::vector<double>& x) {
  double m = 0.0, v = 0.0;
  for (double a : x) m += a;
  m /= static_cast<double>(x.size());
  for (double a : x) v += (a - m) * (a - m);
  return std::sqrt(v / static_cast<double>(x.size() - 1));
}

TEST(Barometer, IsaPressureMatchesStandardAtmosphereTable) {
  // ICAO standard atmosphere: 101325 Pa at 0 m, 89874.6 Pa at 1000 m, 79495.2 Pa at 2000 m.
  EXPECT_NEAR(isa_pressure_pa(0.0, 101325.0, 288.15), 101325.0, 1e-9);
  EXPECT_NEAR(isa_pressure_pa(1000.0, 101325.0, 288.15), 89874.6, 1.0);
  EXPECT_NEAR(isa_pressure_pa(2000.0, 101325.0, 288.15), 79495.2, 1.0);
}

TEST(Barometer, WhiteNoiseStdAndIdealPreset) {
  BaroParams p;
  p.noise.drift_random_walk_m_per_rts = 0.0;
  Barometer baro(p);
  std::vector<double> e;
  for (unsigned k = 0; k < 20000; ++k)
    e.push_back(baro.measure(20000u * k, 12.0).altitude_m - 12.0);
  EXPECT_NEAR(sample_std(e), p.noise.height_sigma_m, 0.1 * p.noise.height_sigma_m);

  p.noise = BaroNoise::ideal();
  Barometer ideal(p);
  VehicleTruth t;
  t.position_ned_m.z() = -35.0;
  const auto s = ideal.update(t);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->altitude_m, 35.0);
  EXPECT_NEAR(s->pressure_pa, isa_pressure_pa(35.0, 101325.0, 288.15), 1e-9);
}

// A step fault moves the altitude and the pressure together (a consumer of either sees it).
TEST(Barometer, OffsetStepMovesAltitudeAndPressureTogether) {
  BaroParams p;
  p.noise = BaroNoise::ideal();
  Barometer baro(p);
  baro.set_offset_m(3.0);
  const BaroSample s = baro.measure(1000, 20.0);
  EXPECT_DOUBLE_EQ(s.altitude_m, 23.0);
  EXPECT_NEAR(s.pressure_pa, isa_pressure_pa(23.0, 101325.0, 288.15), 1e-9);
  baro.set_offset_m(0.0);
  EXPECT_DOUBLE_EQ(baro.measure(2000, 20.0).altitude_m, 20.0);
}

TEST(Barometer, DriftIsARandomWalkOfTheGivenRate) {
  BaroParams p;
  p.noise = BaroNoise::ideal();
  p.noise.drift_random_walk_m_per_rts = 0.05;
  Barometer baro(p);
  std::vector<double> d;
  double last = baro.measure(0, 0.0).altitude_m;
  for (unsigned k = 1; k < 20000; ++k) {
    const double a = baro.measure(20000u * k, 0.0).altitude_m;
    d.push_back(a - last);
    last = a;
  }
  EXPECT_NEAR(sample_std(d), 0.05 * std::sqrt(0.02), 0.1 * 0.05 * std::sqrt(0.02));
}

TEST(Barometer, RateAndDeterminism) {
  Barometer a(BaroParams{}), b(BaroParams{});
  int count = 0;
  VehicleTruth t;
  for (std::uint64_t us = 0; us < 1000000; us += 500) {
    t.time_us = us;
    auto sa = a.update(t);
    auto sb = b.update(t);
    ASSERT_EQ(sa.has_value(), sb.has_value());
    if (sa) {
      ASSERT_EQ(sa->altitude_m, sb->altitude_m);
      ++count;
    }
  }
  EXPECT_EQ(count, 50);
}

TEST(Magnetometer, IdealReadsEarthFieldInBody) {
  MagParams p;
  p.noise = MagNoise::ideal();
  Magnetometer mag(p);
  // Upright tail-sitter, belly north: x_B up, y_B east, z_B north.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY()));
  const MagSample s = mag.measure(0, q);
  const Eigen::Vector3d m = p.earth_field_ned_gauss;
  EXPECT_NEAR(s.field_b_gauss.x(), -m.z(), 1e-12);  // down component appears along -x_B
  EXPECT_NEAR(s.field_b_gauss.y(), m.y(), 1e-12);
  EXPECT_NEAR(s.field_b_gauss.z(), m.x(), 1e-12);
  EXPECT_NEAR(s.field_b_gauss.norm(), m.norm(), 1e-12);
}

TEST(Magnetometer, NoiseStdHardIronAndDeterminism) {
  MagParams p;
  p.hard_iron_offset_b_gauss = Eigen::Vector3d(0.05, -0.02, 0.01);
  Magnetometer a(p), b(p);
  std::vector<double> e;
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  double mean = 0.0;
  for (unsigned k = 0; k < 20000; ++k) {
    const MagSample sa = a.measure(20000u * k, q);
    ASSERT_EQ(sa.field_b_gauss, b.measure(20000u * k, q).field_b_gauss);
    e.push_back(sa.field_b_gauss.y() - p.earth_field_ned_gauss.y());
    mean += e.back() / 20000.0;
  }
  EXPECT_NEAR(sample_std(e), p.noise.field_sigma_gauss, 0.1 * p.noise.field_sigma_gauss);
  EXPECT_NEAR(mean, -0.02, 4.0 * p.noise.field_sigma_gauss / std::sqrt(20000.0));
}

TEST(SensorNoise, IdealTurnsEverythingOff) {
  const SensorNoise n = SensorNoise::ideal();
  EXPECT_EQ(n.imu.gyro_noise_density_radps_per_rthz, 0.0);
  EXPECT_EQ(n.imu.accel_turn_on_bias_sigma_mps2, 0.0);
  EXPECT_EQ(n.gnss.horizontal_position_sigma_m, 0.0);
  EXPECT_EQ(n.baro.drift_random_walk_m_per_rts, 0.0);
  EXPECT_EQ(n.mag.field_sigma_gauss, 0.0);
  const SensorNoise d;
  EXPECT_GT(d.imu.gyro_noise_density_radps_per_rthz, 0.0);
  EXPECT_GT(d.gnss.velocity_sigma_mps, 0.0);
}

}  // namespace
}  // namespace apflight::sitl::sensors
