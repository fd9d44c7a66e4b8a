// SPDX-License-Identifier: BSD-3-Clause
#include "commander/battery_warning.hpp"

#include <gtest/gtest.h>

#include <cmath>

using apflight::commander::BatteryWarning;
using apflight::commander::BatteryWarningLatch;

TEST(BatteryWarning, RisesOnceThroughLowAndCriticalAndStays) {
  BatteryWarningLatch w;
  EXPECT_FALSE(w.update(0.80, 0.15, 0.07));
  EXPECT_EQ(w.level(), BatteryWarning::kNone);
  EXPECT_TRUE(w.update(0.15, 0.15, 0.07));  // at the threshold
  EXPECT_EQ(w.level(), BatteryWarning::kLow);
  EXPECT_FALSE(w.update(0.14, 0.15, 0.07));  // still low: said once
  EXPECT_FALSE(w.update(0.16, 0.15, 0.07));  // a reading that recovers under less load
  EXPECT_EQ(w.level(), BatteryWarning::kLow);
  EXPECT_TRUE(w.update(0.05, 0.15, 0.07));
  EXPECT_EQ(w.level(), BatteryWarning::kCritical);
  EXPECT_FALSE(w.update(0.0, 0.15, 0.07));
  EXPECT_FALSE(w.update(std::nan(""), 0.15, 0.07));
  BatteryWarningLatch jump;  // straight to critical
  EXPECT_TRUE(jump.update(0.02, 0.15, 0.07));
  EXPECT_EQ(jump.level(), BatteryWarning::kCritical);
  EXPECT_FALSE(BatteryWarningLatch().update(std::nan(""), 0.15, 0.07));
}
