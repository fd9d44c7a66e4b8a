// SPDX-License-Identifier: BSD-3-Clause
#include "aero_estimator/cz_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "aero_estimator/butterworth_lowpass.hpp"

namespace apflight::aero_estimator {
namespace {

constexpr double kFs = 400.0, kFc = 10.0;

TEST(ButterworthLowpass2, DcGainAndMinus3dbAtCutoff) {
  ButterworthLowpass2 f;
  ASSERT_TRUE(f.configure(kFs, kFc));
  EXPECT_NEAR(f.gain(0.0, kFs), 1.0, 1e-12);
  // the -3 dB frequency, found by bisection on the exact digital response
  double lo = 1.0, hi = 100.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f.gain(mid, kFs) > M_SQRT1_2 ? lo : hi) = mid;
  }
  EXPECT_NEAR(lo, kFc, 0.02 * kFc);
  // second order: -40 dB / decade well above the cutoff (prewarping makes it steeper still)
  EXPECT_LT(f.gain(100.0, kFs), 0.011);
  EXPECT_GT(f.gain(100.0, kFs), 0.005);
  // monotone (maximally flat, no resonance peak)
  double last = 1.0 + 1e-15;
  for (double fr = 0.5; fr < 200.0; fr += 0.5) {
    EXPECT_LE(f.gain(fr, kFs), last);
    last = f.gain(fr, kFs);
  }
}

// Steady-state amplitude of a simulated sine, independent of the gain() formula.
double simulated_gain(double freq_hz) {
  ButterworthLowpass2 f;
  f.configure(kFs, kFc);
  const int n = static_cast<int>(4.0 * kFs);
  double peak = 0.0;
  for (int i = 0; i < n; ++i) {
    const double y = f.apply(std::sin(2.0 * M_PI * freq_hz * i / kFs));
    if (i > n / 2) peak = std::max(peak, std::abs(y));
  }
  return peak;
}

TEST(ButterworthLowpass2, SimulatedSineResponse) {
  EXPECT_NEAR(simulated_gain(kFc), M_SQRT1_2, 0.01);
  EXPECT_NEAR(simulated_gain(1.0), 1.0, 0.01);
  EXPECT_LT(simulated_gain(100.0), 0.012);
}

TEST(ButterworthLowpass2, StepResponse) {
  ButterworthLowpass2 f;
  f.configure(kFs, kFc);
  f.reset(0.0);
  double peak = 0.0, y = 0.0;
  int t50 = -1;
  for (int i = 0; i < static_cast<int>(kFs); ++i) {
    y = f.apply(1.0);
    peak = std::max(peak, y);
    if (t50 < 0 && y >= 0.5) t50 = i;
  }
  EXPECT_NEAR(y, 1.0, 1e-9);              // unit DC gain
  EXPECT_NEAR(peak - 1.0, 0.043, 0.006);  // 2nd-order Butterworth overshoot 4.3 %
  // 50 % rise of the analog prototype at ~0.0239 s for 10 Hz (t = 1.50 / wc)
  EXPECT_NEAR(t50 / kFs, 1.50 / (2.0 * M_PI * kFc), 0.004);
}

TEST(ButterworthLowpass2, ResetGivesSteadyState) {
  ButterworthLowpass2 f;
  f.configure(kFs, kFc);
  f.reset(-7.5);
  for (int i = 0; i < 50; ++i) EXPECT_NEAR(f.apply(-7.5), -7.5, 1e-12);
}

TEST(ButterworthLowpass2, InvalidCutoffIsPassThrough) {
  ButterworthLowpass2 f;
  EXPECT_FALSE(f.configure(kFs, 250.0));  // above Nyquist
  EXPECT_EQ(f.apply(3.0), 3.0);
  EXPECT_FALSE(f.configure(kFs, std::nan("")));
  EXPECT_FALSE(f.configure(0.0, 10.0));
  EXPECT_EQ(f.apply(-2.0), -2.0);
}

TEST(CzEstimator, ConvergesToTrueCzOnNoisySyntheticData) {
  const CzEstimatorParams p;
  CzEstimator est(p);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.5);  // m/s^2 white accelerometer noise
  const double cz_true = -0.08, speed = 10.0;
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < 2000; ++i) {  // 5 s at 400 Hz
    const CzEstimate e = est.update(cz_true * speed * speed + noise(rng), speed);
    EXPECT_FALSE(e.input_rejected);
    if (i >= 400) {
      sum += e.cz_per_m;
      ++count;
    }
  }
  const double expected = cz_true * speed * speed / (speed * speed + 1.0);  // offset bias 1 %
  // filtered noise ~0.12 m/s^2 (noise bandwidth 1.11 fc), ~90 independent samples averaged:
  // the mean's standard deviation is ~1.2e-4 1/m
  EXPECT_NEAR(sum / count, expected, 0.005 * std::abs(cz_true));
  EXPECT_NEAR(sum / count, cz_true, 0.015 * std::abs(cz_true));
}

TEST(CzEstimator, TracksAChangeWithinTheFilterDelay) {
  CzEstimator est;
  const double speed = 12.0;
  for (int i = 0; i < 400; ++i) est.update(-0.05 * speed * speed, speed);
  double cz = 0.0;
  for (int i = 0; i < 40; ++i) cz = est.update(-0.12 * speed * speed, speed).cz_per_m;  // 0.1 s
  const double expected = -0.12 * speed * speed / (speed * speed + 1.0);
  EXPECT_NEAR(cz, expected, 0.02 * 0.12);
}

TEST(CzEstimator, ClampsAndFlags) {
  CzEstimatorParams p;
  CzEstimator est(p);
  CzEstimate e;
  for (int i = 0; i < 200; ++i) e = est.update(-50.0, 5.0);  // -50 / 26 = -1.9 1/m
  EXPECT_EQ(e.cz_per_m, p.cz_min_per_m);
  EXPECT_TRUE(e.clamped);
  for (int i = 0; i < 400; ++i) e = est.update(+50.0, 5.0);
  EXPECT_EQ(e.cz_per_m, p.cz_max_per_m);
  EXPECT_TRUE(e.clamped);
  // hover (V = 0): bounded by the offset, no division by zero
  est.reset();
  for (int i = 0; i < 400; ++i) e = est.update(0.05, 0.0);
  EXPECT_NEAR(e.cz_per_m, 0.05, 1e-9);
  EXPECT_FALSE(e.clamped);
}

TEST(CzEstimator, NanInputsHoldLastGoodValue) {
  CzEstimator est;
  CzEstimate e;
  for (int i = 0; i < 400; ++i) e = est.update(-6.0, 8.0);
  const double good = e.cz_per_m;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (auto [f, v] : {std::pair{nan, 8.0}, {-6.0, nan}, {inf, 8.0}, {-6.0, inf}, {-6.0, -1.0}}) {
    e = est.update(f, v);
    EXPECT_TRUE(e.input_rejected);
    EXPECT_EQ(e.cz_per_m, good);
    EXPECT_EQ(est.cz_per_m(), good);
  }
  // the filter state was not poisoned: the next good sample continues smoothly
  e = est.update(-6.0, 8.0);
  EXPECT_FALSE(e.input_rejected);
  EXPECT_NEAR(e.cz_per_m, good, 1e-9);
  // NaN before the first good sample: the initial value
  CzEstimator fresh;
  EXPECT_EQ(fresh.update(nan, 3.0).cz_per_m, CzEstimatorParams{}.cz_initial_per_m);
}

TEST(CzEstimator, InvalidParamsGiveConstantSafeEstimate) {
  CzEstimatorParams p;
  p.cutoff_hz = 300.0;  // above Nyquist at 400 Hz
  CzEstimator est(p);
  EXPECT_FALSE(est.params_valid());
  const CzEstimate e = est.update(-6.0, 8.0);
  EXPECT_TRUE(e.params_invalid);
  EXPECT_EQ(e.cz_per_m, 0.0);
  p = CzEstimatorParams{};
  p.cz_min_per_m = 0.2;  // min above max
  EXPECT_FALSE(valid(p));
  p = CzEstimatorParams{};
  p.speed_offset_mps = 0.0;
  EXPECT_FALSE(valid(p));
}

}  // namespace
}  // namespace apflight::aero_estimator
