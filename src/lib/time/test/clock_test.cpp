// SPDX-License-Identifier: BSD-3-Clause
// The clock's helpers for threaded real-time mode.
#include <gtest/gtest.h>

#include "time/clock.hpp"

using namespace apflight;

TEST(Clock, AgeOfAMessageStampedAfterNowWasReadIsZeroNotAWrap) {
  EXPECT_EQ(time::age_us(1000, 1500), 500u);
  EXPECT_EQ(time::age_us(1500, 1500), 0u);
  EXPECT_EQ(time::age_us(1501, 1500), 0u);  // published by another thread meanwhile
}

TEST(Clock, SleepUntilReturnsAtOrAfterTheTarget) {
  ASSERT_FALSE(time::lockstep_enabled());
  const time::Micros target = time::now_us() + 2000;
  time::sleep_until_us(target);
  EXPECT_GE(time::now_us(), target);
  time::sleep_until_us(0);  // a past target returns at once
}
