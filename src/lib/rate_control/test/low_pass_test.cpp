// SPDX-License-Identifier: BSD-3-Clause
#include "rate_control/low_pass.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

using apflight::rate_control::LowPassFilter;

TEST(LowPass, FirstOrderStepIsExactExponential) {
  LowPassFilter f;
  ASSERT_TRUE(f.configure(10.0, 400.0, 1));
  f.reset(0.0);
  for (int n = 1; n <= 100; ++n) {
    const double y = f.apply(1.0);
    EXPECT_NEAR(y, 1.0 - std::exp(-2.0 * std::numbers::pi * 10.0 * n / 400.0), 1e-12);
  }
}

// Steady-state amplitude of a sinusoid through the filter.
double gain_at(LowPassFilter f, double freq_hz, double fs) {
  f.reset(0.0);
  double peak = 0.0;
  const int n = static_cast<int>(fs * 4.0);
  for (int k = 0; k < n; ++k) {
    const double y = f.apply(std::sin(2.0 * std::numbers::pi * freq_hz * k / fs));
    if (k > n / 2) peak = std::max(peak, std::abs(y));
  }
  return peak;
}

TEST(LowPass, ButterworthMinus3dBAtCutoffAndUnityDc) {
  LowPassFilter f;
  ASSERT_TRUE(f.configure(30.0, 400.0, 2));
  EXPECT_NEAR(gain_at(f, 30.0, 400.0), std::sqrt(0.5), 5e-3);
  // 2nd order: -40 dB/decade well above the cutoff (pre-warped bilinear is steeper near Nyquist)
  EXPECT_LT(gain_at(f, 120.0, 400.0), 0.08);
  f.reset(0.0);
  double y = 0.0;
  for (int k = 0; k < 2000; ++k) y = f.apply(2.5);
  EXPECT_NEAR(y, 2.5, 1e-12);
  f.reset(-1.0);  // steady state from the first sample
  EXPECT_NEAR(f.apply(-1.0), -1.0, 1e-12);
}

TEST(LowPass, NonFiniteSampleIsIgnoredAndBadConfigRejected) {
  LowPassFilter f;
  ASSERT_TRUE(f.configure(20.0, 400.0, 2));
  f.reset(1.0);
  EXPECT_DOUBLE_EQ(f.apply(std::numeric_limits<double>::quiet_NaN()), 1.0);
  EXPECT_DOUBLE_EQ(f.apply(std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_NEAR(f.apply(1.0), 1.0, 1e-12);
  EXPECT_FALSE(f.configure(250.0, 400.0, 2));  // above Nyquist
  EXPECT_FALSE(f.configure(20.0, 400.0, 3));
  EXPECT_EQ(f.order(), 0);
  EXPECT_DOUBLE_EQ(f.apply(7.0), 7.0);  // rejected configuration leaves a pass-through
}
