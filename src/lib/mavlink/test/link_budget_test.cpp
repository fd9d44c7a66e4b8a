// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/link_budget.hpp"

#include <gtest/gtest.h>

#include <limits>

using namespace apflight::mavlink;

namespace {
std::array<double, StreamSchedule::kCount> rates(double hb, double sys, double att, double pos,
                                                 double gps, double hud) {
  return {hb, sys, att, pos, gps, hud};
}
}  // namespace

// Frame sizes: a 10-byte MAVLink 2 header, the full payload of the common definitions, a
// 2-byte checksum, for every message of the stream.
TEST(MavlinkLinkBudget, StreamFramesAreHeaderPayloadAndChecksum) {
  EXPECT_EQ(stream_frame_bytes(Stream::kHeartbeat), 10u + 9u + 2u);
  EXPECT_EQ(stream_frame_bytes(Stream::kSysStatus),
            (10u + 31u + 2u) + (10u + 2u + 2u) + (10u + 36u + 2u));
  EXPECT_EQ(stream_frame_bytes(Stream::kAttitude), (10u + 28u + 2u) + (10u + 48u + 2u));
  EXPECT_EQ(stream_frame_bytes(Stream::kPosition), (10u + 28u + 2u) + (10u + 28u + 2u));
  EXPECT_EQ(stream_frame_bytes(Stream::kGps), 10u + 52u + 2u);
  EXPECT_EQ(stream_frame_bytes(Stream::kHud), 10u + 20u + 2u);
}

TEST(MavlinkLinkBudget, RatesAgainstTheBaudRate) {
  // The module's defaults: 1, 2, 20, 10, 5, 10 Hz.
  const auto defaults = rates(1.0, 2.0, 20.0, 10.0, 5.0, 10.0);
  const double need = 21.0 + 2.0 * 105.0 + 20.0 * 100.0 + 10.0 * 80.0 + 5.0 * 64.0 + 10.0 * 32.0;
  const LinkBudget at_57600 = link_budget(defaults, 57600);
  EXPECT_DOUBLE_EQ(at_57600.needed_bytes_per_s, need);
  EXPECT_DOUBLE_EQ(at_57600.capacity_bytes_per_s, 5760.0);  // 8N1: 10 bits a byte
  EXPECT_TRUE(at_57600.fits());
  const LinkBudget at_9600 = link_budget(defaults, 9600);
  EXPECT_FALSE(at_9600.fits());
  EXPECT_NEAR(at_9600.load(), need / 960.0, 1e-12);
  // Streams off (0, negative or not finite) cost nothing.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(link_budget(rates(0.0, -1.0, nan, 0.0, 0.0, 0.0), 9600).needed_bytes_per_s, 0.0);
  EXPECT_FALSE(link_budget(defaults, 0).fits());
}
