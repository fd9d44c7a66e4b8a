// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include "mavlink/pending_commands.hpp"
#include "mavlink/stream_schedule.hpp"

using namespace apflight::mavlink;

TEST(MavlinkStreams, ExactMeanRateOnAJitteryLoopAndNoBurstsAfterAStall) {
  StreamSchedule s;
  s.set_rate(Stream::kAttitude, 20.0, 0);
  s.set_rate(Stream::kGps, 0.0, 0);
  int sent = 0;
  // 10 s polled every 1.3 ms: 200 messages, none of GPS (off).
  for (uint64_t t = 0; t < 10'000'000; t += 1300) {
    sent += s.due(Stream::kAttitude, t);
    EXPECT_FALSE(s.due(Stream::kGps, t));
  }
  EXPECT_EQ(sent, 200);
  // A 1 s stall: one message, then the grid again from now.
  EXPECT_TRUE(s.due(Stream::kAttitude, 11'000'000));
  EXPECT_FALSE(s.due(Stream::kAttitude, 11'001'000));
  EXPECT_EQ(s.wait_us(11'001'000), 49'000u);
}

TEST(MavlinkPendingCommands, MatchedBySequenceExpireAndBounded) {
  PendingCommands p;
  for (uint32_t i = 0; i < PendingCommands::kCapacity; ++i) {
    ASSERT_TRUE(p.add({i, 400, 0, 255, 190, 0, 1000 + i, false}));
  }
  EXPECT_FALSE(p.add({99, 400, 0, 255, 190, 0, 1000, false}));
  PendingCommand c;
  ASSERT_TRUE(p.take(3, &c));
  EXPECT_EQ(c.deadline_us, 1003u);
  EXPECT_FALSE(p.take(3, &c));
  ASSERT_TRUE(p.take_expired(1001, &c));
  EXPECT_EQ(c.sequence, 0u);
  ASSERT_TRUE(p.take_expired(1001, &c));
  EXPECT_EQ(c.sequence, 1u);
  EXPECT_FALSE(p.take_expired(1001, &c));
}

TEST(MavlinkPendingCommands, APlanTakingLongerIsInProgressOnceThenFails) {
  PendingCommands p;
  PendingCommand c;
  ASSERT_TRUE(p.add({7, 20, 0, 255, 190, 1000, 1250, false, true, false}));  // planned (RTL)
  ASSERT_TRUE(p.add({8, 400, 0, 255, 190, 1000, 1250, false, false, false}));
  EXPECT_FALSE(p.mark_in_progress(1249, 10'000, &c));
  ASSERT_TRUE(p.mark_in_progress(1250, 10'000, &c));
  EXPECT_EQ(c.sequence, 7u);
  EXPECT_TRUE(c.in_progress);
  EXPECT_EQ(c.deadline_us, 11'000u);
  EXPECT_FALSE(p.mark_in_progress(1250, 10'000, &c));  // once
  ASSERT_TRUE(p.take_expired(1250, &c));               // the commander's command fails
  EXPECT_EQ(c.sequence, 8u);
  EXPECT_FALSE(p.take_expired(10'999, &c));  // the plan is still awaited
  ASSERT_TRUE(p.take_expired(11'000, &c));
  EXPECT_EQ(c.sequence, 7u);
  ASSERT_TRUE(p.add({9, 192, 0, 255, 190, 1000, 1250, false, true, false}));
  ASSERT_TRUE(p.mark_in_progress(2000, 10'000, &c));
  ASSERT_TRUE(p.take(9, &c));  // the verdict after IN_PROGRESS
  EXPECT_FALSE(p.take_expired(20'000, &c));
}
