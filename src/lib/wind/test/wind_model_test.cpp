// SPDX-License-Identifier: BSD-3-Clause
#include "wind/wind_model.hpp"

#include <gtest/gtest.h>

#include "tests/support/allocation_counter.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace {

using apflight::wind::discrete_gust_ned_mps;
using apflight::wind::dryden_step_first_order;
using apflight::wind::dryden_step_second_order;
using apflight::wind::GustConfig;
using apflight::wind::mil_f_8785c_low_altitude;
using apflight::wind::TurbulenceConfig;
using apflight::wind::WindConfig;
using apflight::wind::WindModel;
using Eigen::Vector3d;

TEST(Wind, ConstantWindIsExact) {
  WindConfig config;
  config.constant_ned_mps = Vector3d(3.5, -1.25, 0.5);
  ASSERT_TRUE(WindModel::validate(config, nullptr));
  WindModel wind(config);
  EXPECT_EQ(wind.current_ned_mps(), config.constant_ned_mps);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(wind.step(0.0025, 10.0 + i, 12.0), config.constant_ned_mps);
  }
  EXPECT_NEAR(wind.time_s(), 2.5, 1e-12);
}

TEST(Wind, OneMinusCosineGustShape) {
  const GustConfig gust{2.0, 4.0, Vector3d(3.0, -1.0, 0.5)};
  const Vector3d a = gust.amplitude_ned_mps;
  // w(t) = A/2 (1 - cos(2 pi (t - 2) / 4)):
  //   t = 3: A/2 (1 - cos(pi/2)) = A/2;  t = 4: A/2 (1 - cos(pi)) = A;  t = 2 + 2/3: A/4
  EXPECT_EQ(discrete_gust_ned_mps(gust, 1.999), Vector3d::Zero());
  EXPECT_EQ(discrete_gust_ned_mps(gust, 2.0), Vector3d::Zero());
  EXPECT_LT((discrete_gust_ned_mps(gust, 3.0) - 0.5 * a).norm(), 1e-15);
  EXPECT_LT((discrete_gust_ned_mps(gust, 4.0) - a).norm(), 1e-15);
  EXPECT_LT((discrete_gust_ned_mps(gust, 2.0 + 2.0 / 3.0) - 0.25 * a).norm(), 1e-15);
  EXPECT_LT((discrete_gust_ned_mps(gust, 5.0) - 0.5 * a).norm(), 1e-15);
  EXPECT_LT(discrete_gust_ned_mps(gust, 6.0).norm(), 1e-15);
  EXPECT_EQ(discrete_gust_ned_mps(gust, 6.001), Vector3d::Zero());
  EXPECT_EQ(discrete_gust_ned_mps(gust, std::nan("")), Vector3d::Zero());
  EXPECT_EQ(discrete_gust_ned_mps(GustConfig{0.0, 0.0, a}, 0.0), Vector3d::Zero());

  // Through the model: constant + two overlapping gusts, dt = 0.25 (exact binary times).
  WindConfig config;
  config.constant_ned_mps = Vector3d(1.0, 0.0, 0.0);
  config.gusts = {gust, GustConfig{3.0, 2.0, Vector3d(0.0, 2.0, 0.0)}};
  WindModel wind(config);
  for (int k = 1; k <= 40; ++k) {
    const Vector3d w = wind.step(0.25, 30.0, 10.0);
    const double t = 0.25 * k;
    Vector3d expect = config.constant_ned_mps;
    if (t >= 2.0 && t <= 6.0)
      expect += 0.5 * (1.0 - std::cos(std::numbers::pi * (t - 2.0) / 2.0)) * a;
    if (t >= 3.0 && t <= 5.0) expect.y() += 1.0 - std::cos(std::numbers::pi * (t - 3.0));
    EXPECT_LT((w - expect).norm(), 1e-14) << "t = " << t;
  }
}

TEST(Wind, DrydenDiscretisationKeepsUnitCovariance) {
  // Stationarity of the scaled states: Phi Phi^T + L L^T = I, for both evaluation paths of Q
  // (series below r = 0.25, closed form above).
  for (double r : {1e-3, 0.01, 0.1, 0.2499, 0.2501, 0.5, 1.0, 3.0, 20.0}) {
    const auto s1 = dryden_step_first_order(r);
    EXPECT_NEAR(s1.phi * s1.phi + s1.noise_gain * s1.noise_gain, 1.0, 1e-14) << r;
    const auto s = dryden_step_second_order(r);
    Eigen::Matrix2d phi, chol;
    phi << s.phi[0], s.phi[1], s.phi[2], s.phi[3];
    chol << s.noise_gain[0], s.noise_gain[1], s.noise_gain[2], s.noise_gain[3];
    const Eigen::Matrix2d sum = phi * phi.transpose() + chol * chol.transpose();
    EXPECT_LT((sum - Eigen::Matrix2d::Identity()).norm(), 1e-13) << r;
  }
  // Tiny r: q11 = 4 int_0^r s^2 e^-2s ds = (4/3) r^3 (1 - 3r/2 + ...), which I - Phi Phi^T would
  // have lost entirely to cancellation at r = 1e-6.
  const double r = 1e-6;
  const auto s = dryden_step_second_order(r);
  EXPECT_NEAR(s.noise_gain[0] * s.noise_gain[0] / (4.0 / 3.0 * r * r * r), 1.0 - 1.5 * r, 1e-9);
  // l22^2 = det(Q) / q11 -> r: the fresh noise of the second state.
  EXPECT_NEAR(s.noise_gain[3] * s.noise_gain[3] / r, 1.0, 1e-3);
  EXPECT_EQ(dryden_step_second_order(0.0).noise_gain[0], 0.0);
  EXPECT_EQ(dryden_step_second_order(std::nan("")).phi[0], 1.0);
}

TEST(Wind, MilF8785cLowAltitudeScales) {
  // h = 50 m = 164.042 ft, base = 0.177 + 0.000823 * 164.042 = 0.3120066, base^0.4 = 0.6275748
  // sigma_w = 0.1 * 7.7 = 0.77, sigma_u = 0.77 / 0.6275748 = 1.2269454,
  // L_w = 50 m, L_u = 164.042 / 0.6275748^3 ft = 202.28959 m.
  const auto s = mil_f_8785c_low_altitude(7.7, 50.0);
  EXPECT_NEAR(s.sigma_uvw_mps.z(), 0.77, 1e-12);
  EXPECT_NEAR(s.sigma_uvw_mps.x(), 1.2269453927020777, 1e-9);
  EXPECT_NEAR(s.sigma_uvw_mps.y(), 1.2269453927020777, 1e-9);
  EXPECT_NEAR(s.length_uvw_m.z(), 50.0, 1e-9);
  EXPECT_NEAR(s.length_uvw_m.x(), 202.28958863483254, 1e-7);
  // Below 10 ft (and NaN) the 10 ft values: L_w = 3.048 m, L_u = 23.0548 m, sigma_u = 1.5114932.
  for (double h : {0.0, -5.0, std::nan("")}) {
    const auto low = mil_f_8785c_low_altitude(7.7, h);
    EXPECT_NEAR(low.length_uvw_m.z(), 3.048, 1e-12);
    EXPECT_NEAR(low.length_uvw_m.x(), 23.05480061160221, 1e-9);
    EXPECT_NEAR(low.sigma_uvw_mps.x(), 1.511493188844498, 1e-9);
  }
}

struct Stats {
  Vector3d mean = Vector3d::Zero();
  Vector3d stddev = Vector3d::Zero();
  Vector3d autocorrelation = Vector3d::Zero();  // normalised, at the given lag per axis
};

Stats run_stats(const WindConfig& config, int steps, double dt, double altitude, double airspeed,
                const Eigen::Vector3i& lag) {
  WindModel wind(config);
  std::vector<Vector3d> samples(static_cast<std::size_t>(steps));
  for (auto& s : samples) {
    wind.step(dt, altitude, airspeed);
    s = wind.turbulence_uvw_mps();
  }
  Stats st;
  for (const auto& s : samples) st.mean += s;
  st.mean /= steps;
  Vector3d var = Vector3d::Zero(), cov = Vector3d::Zero();
  for (int i = 0; i < steps; ++i) {
    const Vector3d d = samples[static_cast<std::size_t>(i)] - st.mean;
    var += d.cwiseProduct(d);
    for (int a = 0; a < 3; ++a) {
      if (i + lag[a] < steps) {
        cov[a] += d[a] * (samples[static_cast<std::size_t>(i + lag[a])][a] - st.mean[a]);
      }
    }
  }
  st.stddev = (var / (steps - 1)).cwiseSqrt();
  st.autocorrelation = cov.cwiseQuotient(var);
  return st;
}

TEST(Wind, TurbulenceStatisticsSmallSteps) {
  // V dt = 0.3 m per step: r = 0.3 / 90 (u, v) and 0.01 (w), the series path of Q.
  WindConfig config;
  config.turbulence.enabled = true;
  config.turbulence.scales = TurbulenceConfig::Scales::kFixed;
  config.turbulence.sigma_uvw_mps = Vector3d(1.5, 1.0, 0.7);
  config.turbulence.length_uvw_m = Vector3d(90.0, 90.0, 30.0);
  config.turbulence.seed = 42;
  ASSERT_TRUE(WindModel::validate(config, nullptr));
  // Lag of one length scale: 300 steps (u, v), 100 steps (w).
  const Stats st = run_stats(config, 1'000'000, 0.02, 40.0, 15.0, Eigen::Vector3i(300, 300, 100));
  for (int a = 0; a < 3; ++a) {
    const double sigma = config.turbulence.sigma_uvw_mps[a];
    EXPECT_NEAR(st.stddev[a], sigma, 0.1 * sigma) << "axis " << a;
    EXPECT_NEAR(st.mean[a], 0.0, 0.1 * sigma) << "axis " << a;
  }
  // Dryden correlation at separation L: u e^-1 = 0.368, v and w (1 - 1/2) e^-1 = 0.184.
  EXPECT_NEAR(st.autocorrelation[0], std::exp(-1.0), 0.05);
  EXPECT_NEAR(st.autocorrelation[1], 0.5 * std::exp(-1.0), 0.05);
  EXPECT_NEAR(st.autocorrelation[2], 0.5 * std::exp(-1.0), 0.05);
}

TEST(Wind, TurbulenceStatisticsLargeSteps) {
  // V dt = 10 m: r = 1 (u, v), 2 (w): the closed-form path. Lag one step: u e^-1,
  // v (1 - 1/2) e^-1, w (1 - 2/2) e^-2 = 0.
  WindConfig config;
  config.turbulence.enabled = true;
  config.turbulence.scales = TurbulenceConfig::Scales::kFixed;
  config.turbulence.sigma_uvw_mps = Vector3d(2.0, 1.2, 0.4);
  config.turbulence.length_uvw_m = Vector3d(10.0, 10.0, 5.0);
  config.turbulence.seed = 7;
  const Stats st = run_stats(config, 200'000, 0.5, 40.0, 20.0, Eigen::Vector3i(1, 1, 1));
  for (int a = 0; a < 3; ++a) {
    const double sigma = config.turbulence.sigma_uvw_mps[a];
    EXPECT_NEAR(st.stddev[a], sigma, 0.1 * sigma) << "axis " << a;
    EXPECT_NEAR(st.mean[a], 0.0, 0.05 * sigma) << "axis " << a;
  }
  EXPECT_NEAR(st.autocorrelation[0], std::exp(-1.0), 0.02);
  EXPECT_NEAR(st.autocorrelation[1], 0.5 * std::exp(-1.0), 0.02);
  EXPECT_NEAR(st.autocorrelation[2], 0.0, 0.02);
}

TEST(Wind, MilF8785cTurbulenceIntensityAtAltitude) {
  WindConfig config;
  config.turbulence.enabled = true;  // default scales: MIL-F-8785C, W20 = 7.7 m/s
  config.turbulence.seed = 3;
  const auto expect = mil_f_8785c_low_altitude(7.7, 20.0);
  // r_u = 15 * 0.5 / L_u; long run in units of L_u.
  const Stats st = run_stats(config, 400'000, 0.5, 20.0, 15.0, Eigen::Vector3i(1, 1, 1));
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(st.stddev[a], expect.sigma_uvw_mps[a], 0.1 * expect.sigma_uvw_mps[a]) << a;
  }
}

TEST(Wind, SameSeedSameSequenceAndAxes) {
  WindConfig config;
  config.constant_ned_mps = Vector3d(0.0, 5.0, 0.0);  // from the west: u axis = east
  config.turbulence.enabled = true;
  config.turbulence.scales = TurbulenceConfig::Scales::kFixed;
  config.turbulence.sigma_uvw_mps = Vector3d(2.0, 0.0, 0.0);  // longitudinal only
  config.turbulence.seed = 99;
  WindModel a(config), b(config);
  config.turbulence.seed = 100;
  WindModel c(config);
  std::vector<Vector3d> first;
  bool differs = false;
  for (int i = 0; i < 5000; ++i) {
    const Vector3d wa = a.step(0.01, 30.0, 12.0);
    EXPECT_EQ(wa, b.step(0.01, 30.0, 12.0));
    differs |= (wa != c.step(0.01, 30.0, 12.0));
    first.push_back(wa);
    EXPECT_EQ(wa.x(), 0.0);  // u along east: north and down untouched
    EXPECT_EQ(wa.z(), 0.0);
  }
  EXPECT_TRUE(differs);
  a.reset();
  for (const Vector3d& w : first) ASSERT_EQ(a.step(0.01, 30.0, 12.0), w);
}

TEST(Wind, StepDoesNotAllocate) {
  WindConfig config;
  config.gusts = {GustConfig{0.1, 0.5, Vector3d(1, 2, 3)}, GustConfig{0.3, 0.2, Vector3d::Ones()}};
  config.turbulence.enabled = true;
  WindModel wind(config);
  const long before = allocation_count();
  Vector3d sum = Vector3d::Zero();
  for (int i = 0; i < 1000; ++i) sum += wind.step(0.001, 5.0 + 0.1 * i, 3.0 + 0.01 * i);
  wind.reset();
  EXPECT_EQ(allocation_count(), before);
  EXPECT_GT(before, 0);  // the counter is live: the gust vector was allocated
  EXPECT_TRUE(sum.allFinite());
}

TEST(Wind, BadInputsAreSafe) {
  WindConfig config;
  config.turbulence.enabled = true;
  WindModel wind(config);
  const Vector3d before = wind.current_ned_mps();
  EXPECT_EQ(wind.step(std::nan(""), 10.0, 10.0), before);
  EXPECT_EQ(wind.step(-0.1, 10.0, 10.0), before);
  EXPECT_EQ(wind.time_s(), 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 100; ++i) {
    EXPECT_TRUE(wind.step(0.01, std::nan(""), inf).allFinite());
    EXPECT_TRUE(wind.step(0.01, 1e9, std::nan("")).allFinite());
    EXPECT_TRUE(wind.step(1e6, 0.0, 0.0).allFinite());
  }
  std::string error;
  WindConfig bad;
  bad.gusts = {GustConfig{0.0, 0.0, Vector3d::Ones()}};
  EXPECT_FALSE(WindModel::validate(bad, &error));
  EXPECT_NE(error.find("gust 0"), std::string::npos);
  bad = WindConfig{};
  bad.turbulence.length_uvw_m.z() = 0.0;
  EXPECT_FALSE(WindModel::validate(bad, &error));
  EXPECT_NE(error.find("length_uvw_m"), std::string::npos);
  bad = WindConfig{};
  bad.constant_ned_mps.x() = std::nan("");
  EXPECT_FALSE(WindModel::validate(bad, &error));
}

}  // namespace
