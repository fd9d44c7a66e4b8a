// SPDX-License-Identifier: BSD-3-Clause
#include "dshot/dshot_frame.hpp"

#include <gtest/gtest.h>

#include <limits>

using namespace apflight::dshot;

// Expected words worked out by hand from the frame layout (value << 5 | telemetry << 4 | crc,
// crc = (v ^ v >> 4 ^ v >> 8) & 0xF with v = value << 1 | telemetry).
TEST(DshotFrame, HandComputedWords) {
  // 1046: v = 0x82C, 0x82C ^ 0x082 ^ 0x008 = 0x8A6 -> crc 6
  EXPECT_EQ(encode_frame(1046, false), 0x82C6);
  // with telemetry: v = 0x82D -> 0x8A7 -> crc 7
  EXPECT_EQ(encode_frame(1046, true), 0x82D7);
  // 48 (throttle zero): v = 0x060, 0x060 ^ 0x006 = 0x066 -> crc 6
  EXPECT_EQ(encode_frame(48, false), 0x0606);
  // 2047: v = 0xFFE, 0xFFE ^ 0x0FF ^ 0x00F = 0xF0E -> crc 0xE
  EXPECT_EQ(encode_frame(2047, false), 0xFFEE);
  EXPECT_EQ(encode_frame(0, false), 0x0000);  // motor stop
  // command 1 with telemetry: v = 0x003 -> crc 3
  EXPECT_EQ(encode_frame(1, true), 0x0033);
  EXPECT_EQ(encode_frame(5000, false), encode_frame(2047, false));  // unrepresentable: clamped
}

TEST(DshotFrame, DecodeRoundTripAndCrcRejection) {
  for (std::uint16_t v = 0; v <= 2047; ++v) {
    for (bool t : {false, true}) {
      const auto frame = encode_frame(v, t);
      const auto d = decode_frame(frame);
      ASSERT_TRUE(d.has_value());
      EXPECT_EQ(d->value, v);
      EXPECT_EQ(d->telemetry, t);
      // every single-bit error is detected (the 4-bit XOR checksum covers each nibble)
      for (int bit = 0; bit < 16; ++bit) {
        ASSERT_FALSE(decode_frame(static_cast<std::uint16_t>(frame ^ (1u << bit))).has_value())
            << "value " << v << " bit " << bit;
      }
    }
  }
}

TEST(DshotFrame, ThrottleMapping) {
  EXPECT_EQ(throttle_to_value(0.0), 48);
  EXPECT_EQ(throttle_to_value(1.0), 2047);
  EXPECT_EQ(throttle_to_value(0.5), 1048);  // 48 + round(999.5)
  EXPECT_EQ(throttle_to_value(-0.2), 48);
  EXPECT_EQ(throttle_to_value(7.0), 2047);
  EXPECT_EQ(throttle_to_value(std::numeric_limits<double>::quiet_NaN()), 48);
  EXPECT_EQ(throttle_to_value(std::numeric_limits<double>::infinity()), 48);
  EXPECT_DOUBLE_EQ(value_to_throttle(48), 0.0);
  EXPECT_DOUBLE_EQ(value_to_throttle(2047), 1.0);
  EXPECT_DOUBLE_EQ(value_to_throttle(20), 0.0);  // a command is not a throttle
  for (std::uint16_t v = 48; v <= 2047; ++v) EXPECT_EQ(throttle_to_value(value_to_throttle(v)), v);
}
