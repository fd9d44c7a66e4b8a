// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/sensor_topics.hpp"

#include <gtest/gtest.h>

namespace apflight::hitl_module {
namespace {

TEST(BoardClock, SamplesKeepTheSimulatorsSpacingDespiteDeliveryJitter) {
  BoardClock c;
  // The simulator's samples every 2500 us; the board (clock 1 s ahead) gets them 300-900 us late.
  const uint64_t delays_us[] = {900, 300, 700, 500, 800, 300, 600};
  uint64_t previous = 0;
  for (int i = 0; i < 7; ++i) {
    const uint64_t sim_us = 10'000 + 2500u * static_cast<uint64_t>(i);
    const uint64_t stamp = c.on_sample(sim_us, 1'000'000 + sim_us + delays_us[i]);
    EXPECT_LE(stamp, 1'000'000 + sim_us + delays_us[i]);  // never in the future
    if (i >= 2) {
      EXPECT_EQ(stamp - previous, 2500u);  // once the fastest delivery is seen
    }
    previous = stamp;
  }
  EXPECT_EQ(c.to_board(100'000), 1'100'300u);
}

TEST(BoardClock, ALateSampleIsStampedWhenItWasTaken) {
  BoardClock c;
  c.on_sample(0, 1'000'300);
  // Delivered 40 ms late (a stalled simulator): stamped at its time, so its age shows.
  EXPECT_EQ(c.on_sample(2500, 1'042'800), 1'002'800u);
}

TEST(BoardClock, FollowsADriftingClockWindowByWindow) {
  BoardClock c;
  uint64_t stamp = 0;
  // The board's clock gains 1 ms a second on the simulator's.
  for (uint64_t t = 0; t <= 3'000'000; t += 2500) stamp = c.on_sample(t, t + t / 1000 + 500);
  EXPECT_NEAR(static_cast<double>(stamp), 3'000'000.0 + 3000.0 + 500.0, 1100.0);
}

TEST(SensorTopics, GnssAccuracyIsTheWorseOfTheTwo) {
  hitl::GnssReading g;
  g.horizontal_std_m = 0.02f;
  g.vertical_std_m = 0.05f;
  g.fix_type = 6;
  const msg::SensorGnss m = gnss_topic(g, 100, 200, 0.05f);
  EXPECT_FLOAT_EQ(m.position_std_m, 0.05f);
  EXPECT_FLOAT_EQ(m.velocity_std_mps, 0.05f);
  EXPECT_EQ(m.timestamp_sample, 100u);
  EXPECT_EQ(m.timestamp, 200u);
  EXPECT_EQ(m.fix_type, 6);
}

}  // namespace
}  // namespace apflight::hitl_module
