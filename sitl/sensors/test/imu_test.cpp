// SPDX-License-Identifier: BSD-3-Clause
// IMU model: noise statistics against the parameters, bias behaviour, saturation, schedule,
// determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sensors/imu.hpp"

namespace apflight::sitl::sensors {
namespace {

struct Stats {
  double mean = 0.0;
  double std = 0.0;
};

Stats stats(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (double v : x) s.std += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(x.size() - 1));
  return s;
}

ImuParams white_only() {
  ImuParams p;
  p.noise.gyro_bias_random_walk_radps_per_rts = 0.0;
  p.noise.accel_bias_random_walk_mps2_per_rts = 0.0;
  p.noise.gyro_turn_on_bias_sigma_radps = 0.0;
  p.noise.accel_turn_on_bias_sigma_mps2 = 0.0;
  return p;
}

TEST(Imu, WhiteNoiseStdMatchesDensity) {
  const ImuParams p = white_only();
  Imu imu(p);
  const Eigen::Vector3d sf(0.3, -0.2, -9.8), rate(0.1, 0.2, -0.3);
  std::vector<double> g[3], a[3];
  for (int k = 0; k < 40000; ++k) {
    const ImuSample s = imu.measure(2500u * static_cast<unsigned>(k), sf, rate);
    for (int i = 0; i < 3; ++i) {
      g[i].push_back(s.gyro_b_radps(i));
      a[i].push_back(s.accel_b_mps2(i));
    }
  }
  const double g_sigma = p.noise.gyro_noise_density_radps_per_rthz * std::sqrt(p.rate_hz);
  const double a_sigma = p.noise.accel_noise_density_mps2_per_rthz * std::sqrt(p.rate_hz);
  for (int i = 0; i < 3; ++i) {
    const Stats sg = stats(g[i]), sa = stats(a[i]);
    EXPECT_NEAR(sg.std, g_sigma, 0.1 * g_sigma) << i;
    EXPECT_NEAR(sa.std, a_sigma, 0.1 * a_sigma) << i;
    EXPECT_NEAR(sg.mean, rate(i), 4.0 * g_sigma / std::sqrt(40000.0));
    EXPECT_NEAR(sa.mean, sf(i), 4.0 * a_sigma / std::sqrt(40000.0));
  }
}

TEST(Imu, BiasRandomWalkIncrementsMatchParameter) {
  ImuParams p = ImuParams{};
  p.noise = ImuNoise::ideal();
  p.noise.gyro_bias_random_walk_radps_per_rts = 1e-3;
  p.noise.accel_bias_random_walk_mps2_per_rts = 2e-2;
  Imu imu(p);
  std::vector<double> dg, da;
  ImuSample last = imu.measure(0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (int k = 1; k < 20000; ++k) {
    const ImuSample s = imu.measure(2500u * static_cast<unsigned>(k), Eigen::Vector3d::Zero(),
                                    Eigen::Vector3d::Zero());
    dg.push_back(s.gyro_b_radps.x() - last.gyro_b_radps.x());
    da.push_back(s.accel_b_mps2.z() - last.accel_b_mps2.z());
    last = s;
  }
  const double sqrt_dt = std::sqrt(0.0025);
  EXPECT_NEAR(stats(dg).std, 1e-3 * sqrt_dt, 0.1 * 1e-3 * sqrt_dt);
  EXPECT_NEAR(stats(da).std, 2e-2 * sqrt_dt, 0.1 * 2e-2 * sqrt_dt);
}

TEST(Imu, TurnOnBiasIsConstantPerUnitAndSpreadAcrossSeeds) {
  ImuParams p;
  p.noise = ImuNoise::ideal();
  p.noise.gyro_turn_on_bias_sigma_radps = 0.01;
  std::vector<double> biases;
  for (std::uint64_t seed = 1; seed <= 3000; ++seed) {
    p.seed = seed;
    Imu imu(p);
    const double b0 =
        imu.measure(0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).gyro_b_radps.y();
    const double b1 =
        imu.measure(1000000, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).gyro_b_radps.y();
    ASSERT_EQ(b0, b1);
    biases.push_back(b0);
  }
  EXPECT_NEAR(stats(biases).std, 0.01, 0.001);
}

TEST(Imu, IdealPresetOutputsTruth) {
  ImuParams p;
  p.noise = ImuNoise::ideal();
  Imu imu(p);
  const Eigen::Vector3d sf(1.0, 2.0, -9.8), rate(0.5, -0.5, 1.0);
  for (unsigned k = 0; k < 100; ++k) {
    const ImuSample s = imu.measure(2500u * k, sf, rate);
    EXPECT_EQ(s.accel_b_mps2, sf);
    EXPECT_EQ(s.gyro_b_radps, rate);
  }
}

TEST(Imu, SaturatesAtTheRanges) {
  ImuParams p;
  p.noise = ImuNoise::ideal();
  Imu imu(p);
  const ImuSample s = imu.measure(0, Eigen::Vector3d(500.0, -1.0, -500.0),
                                  Eigen::Vector3d(0.0, 100.0, std::nan("")));
  EXPECT_TRUE(s.accel_clipped);
  EXPECT_TRUE(s.gyro_clipped);
  EXPECT_EQ(s.accel_b_mps2, Eigen::Vector3d(p.accel_range_mps2, -1.0, -p.accel_range_mps2));
  EXPECT_EQ(s.gyro_b_radps, Eigen::Vector3d(0.0, p.gyro_range_radps, 0.0));
  const ImuSample ok = imu.measure(2500, Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, 1));
  EXPECT_FALSE(ok.accel_clipped || ok.gyro_clipped);
}

TEST(Imu, RateScheduleAt2kHzTicks) {
  Imu imu(ImuParams{});
  int count = 0;
  VehicleTruth t;
  for (std::uint64_t us = 0; us < 1000000; us += 500) {
    t.time_us = us;
    if (auto s = imu.update(t)) {
      EXPECT_EQ(s->timestamp_us % 2500, 0u);
      EXPECT_EQ(s->timestamp_us, us);
      ++count;
    }
  }
  EXPECT_EQ(count, 400);
}

TEST(Imu, SameSeedSameOutputsDifferentSeedDifferent) {
  ImuParams p;
  Imu a(p), b(p);
  p.seed = 99;
  Imu c(p);
  bool any_difference = false;
  for (unsigned k = 0; k < 1000; ++k) {
    const Eigen::Vector3d sf(0, 0, -9.8), rate(0.1 * k, 0, 0);
    const ImuSample sa = a.measure(2500u * k, sf, rate), sb = b.measure(2500u * k, sf, rate),
                    sc = c.measure(2500u * k, sf, rate);
    ASSERT_EQ(sa.accel_b_mps2, sb.accel_b_mps2);
    ASSERT_EQ(sa.gyro_b_radps, sb.gyro_b_radps);
    any_difference = any_difference || sa.gyro_b_radps != sc.gyro_b_radps;
  }
  EXPECT_TRUE(any_difference);
}

TEST(Imu, InvalidParamsReported) {
  ImuParams p;
  p.rate_hz = 0.0;
  EXPECT_NE(imu_params_error(p), nullptr);
  p = ImuParams{};
  p.noise.accel_noise_density_mps2_per_rthz = -1.0;
  EXPECT_NE(imu_params_error(p), nullptr);
  EXPECT_EQ(imu_params_error(ImuParams{}), nullptr);
}

}  // namespace
}  // namespace apflight::sitl::sensors
