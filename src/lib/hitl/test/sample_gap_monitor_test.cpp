// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/sample_gap_monitor.hpp"

#include <gtest/gtest.h>

namespace apflight::hitl {
namespace {

constexpr uint64_t kPeriodUs = 2500;  // 400 Hz

// Samples every 2.5 ms from t0_us up to (not including) t1_us.
void feed(SampleGapMonitor& m, uint64_t t0_us, uint64_t t1_us) {
  for (uint64_t t = t0_us; t < t1_us; t += kPeriodUs) EXPECT_NE(m.on_sample(t), StreamState::kLost);
}

TEST(SampleGapMonitor, NoDataUntilTheFirstSample) {
  SampleGapMonitor m({20'000, 200'000});
  EXPECT_EQ(m.check(1'000'000), StreamState::kNoData);
  EXPECT_EQ(m.on_sample(1'000'000), StreamState::kNoData);
  EXPECT_EQ(m.check(1'002'500), StreamState::kFresh);
  EXPECT_EQ(m.stats().gaps, 0u);
}

TEST(SampleGapMonitor, A50msGapIsFlaggedAndCountedOnceNotALoss) {
  SampleGapMonitor m({20'000, 200'000});
  feed(m, 0, 100'000);
  const uint64_t last = 100'000 - kPeriodUs;
  EXPECT_EQ(m.check(last + 10'000), StreamState::kFresh);
  EXPECT_EQ(m.check(last + 30'000), StreamState::kGap);
  bool lost = true;
  EXPECT_EQ(m.check(last + 45'000, &lost), StreamState::kGap);
  EXPECT_FALSE(lost);
  EXPECT_EQ(m.on_sample(last + 50'000), StreamState::kGap);
  EXPECT_EQ(m.stats().gaps, 1u);
  EXPECT_EQ(m.stats().losses, 0u);
  EXPECT_EQ(m.stats().longest_gap_us, 50'000u);
  feed(m, last + 52'500, last + 200'000);
  EXPECT_EQ(m.stats().gaps, 1u);
}

TEST(SampleGapMonitor, A300msGapBecomesALossOnceAndEndsAsAGap) {
  SampleGapMonitor m({20'000, 200'000});
  feed(m, 0, 50'000);
  const uint64_t last = 50'000 - kPeriodUs;
  bool lost = false;
  EXPECT_EQ(m.check(last + 150'000, &lost), StreamState::kGap);
  EXPECT_FALSE(lost);
  EXPECT_EQ(m.check(last + 201'000, &lost), StreamState::kLost);
  EXPECT_TRUE(lost);
  EXPECT_EQ(m.check(last + 250'000, &lost), StreamState::kLost);
  EXPECT_FALSE(lost);  // said once
  EXPECT_EQ(m.on_sample(last + 300'000), StreamState::kLost);
  EXPECT_EQ(m.stats().losses, 1u);
  EXPECT_EQ(m.stats().gaps, 1u);
  EXPECT_EQ(m.stats().longest_gap_us, 300'000u);
  EXPECT_EQ(m.check(last + 301'000), StreamState::kFresh);
}

TEST(SampleGapMonitor, ALossNobodyCheckedIsCountedWhenTheStreamReturns) {
  SampleGapMonitor m({20'000, 200'000});
  m.on_sample(0);
  EXPECT_EQ(m.on_sample(500'000), StreamState::kLost);
  EXPECT_EQ(m.stats().losses, 1u);
}

TEST(SampleGapMonitor, ConfigNeedsTheLossLongerThanTheGap) {
  EXPECT_TRUE((GapMonitorConfig{20'000, 200'000}.valid()));
  EXPECT_FALSE((GapMonitorConfig{20'000, 20'000}.valid()));
  EXPECT_FALSE((GapMonitorConfig{0, 20'000}.valid()));
}

}  // namespace
}  // namespace apflight::hitl
