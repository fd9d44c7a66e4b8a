// SPDX-License-Identifier: BSD-3-Clause
#include "dshot/dshot_line.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

using namespace apflight::dshot;

TEST(DshotLine, TimingRounding) {
  const auto t8 = make_line_timing(8);
  ASSERT_TRUE(t8);
  EXPECT_EQ(t8->one_high_ticks, 6);   // 6 x 208.3 ns = 1.25 us
  EXPECT_EQ(t8->zero_high_ticks, 3);  // 0.625 us
  EXPECT_NEAR(t8->tick_ns() * t8->one_high_ticks, 1250.0, 1e-9);
  const auto t20 = make_line_timing(20);
  ASSERT_TRUE(t20);
  EXPECT_EQ(t20->one_high_ticks, 15);
  EXPECT_EQ(t20->zero_high_ticks, 8);  // 7.5 rounds up
  const auto t3 = make_line_timing(3);
  ASSERT_TRUE(t3);
  EXPECT_EQ(t3->one_high_ticks, 2);
  EXPECT_EQ(t3->zero_high_ticks, 1);
  EXPECT_FALSE(make_line_timing(2));  // a '1' would never go low
  EXPECT_FALSE(make_line_timing(0));
  EXPECT_FALSE(make_line_timing(2000));
}

TEST(DshotLine, PwmDutyBufferByHand) {
  // 0x82C6 = 1000 0010 1100 0110, N = 20: '1' -> 15, '0' -> 8, then two low slots
  const std::array<std::uint16_t, 18> expected{15, 8, 8, 8, 8,  8,  15, 8, 15,
                                               15, 8, 8, 8, 15, 15, 8,  0, 0};
  std::array<std::uint16_t, 18> buf{};
  buf.fill(0xAAAA);
  ASSERT_EQ(encode_pwm_duty(0x82C6, *make_line_timing(20), buf), kPwmSlotsPerFrame);
  EXPECT_EQ(buf, expected);
  std::array<std::uint16_t, 17> small{};
  EXPECT_EQ(encode_pwm_duty(0x82C6, *make_line_timing(20), small), 0u);
}

TEST(DshotLine, SpiBitstreamByHand) {
  // N = 8: '1' = 11111100 = 0xFC, '0' = 11100000 = 0xE0, one byte per bit of 0x82C6
  const std::array<std::uint8_t, 16> expected8{0xFC, 0xE0, 0xE0, 0xE0, 0xE0, 0xE0, 0xFC, 0xE0,
                                               0xFC, 0xFC, 0xE0, 0xE0, 0xE0, 0xFC, 0xFC, 0xE0};
  std::array<std::uint8_t, 16> buf8{};
  ASSERT_EQ(encode_spi_bitstream(0x82C6, *make_line_timing(8), buf8), 16u);
  EXPECT_EQ(buf8, expected8);
  // N = 3 (bits straddle bytes): '1' = 110, '0' = 100;
  // 110 100 100 100 100 100 110 100 | 110 110 100 100 100 110 110 100
  // = 11010010 01001001 00110100 11011010 01001001 10110100
  const std::array<std::uint8_t, 6> expected3{0xD2, 0x49, 0x34, 0xDA, 0x49, 0xB4};
  std::array<std::uint8_t, 6> buf3{};
  ASSERT_EQ(encode_spi_bitstream(0x82C6, *make_line_timing(3), buf3), 6u);
  EXPECT_EQ(buf3, expected3);
  std::array<std::uint8_t, 5> small{};
  EXPECT_EQ(encode_spi_bitstream(0x82C6, *make_line_timing(3), small), 0u);
}

TEST(DshotLine, DecodersRoundTripAndRejectGarbage) {
  for (std::uint16_t n : {3, 4, 7, 8, 13, 20, 40}) {
    const auto timing = *make_line_timing(n);
    std::vector<std::uint8_t> spi(2 * n);
    std::array<std::uint16_t, kPwmSlotsPerFrame> pwm{};
    for (std::uint16_t v = 0; v <= 2047; v += 37) {
      const DecodedFrame want{v, (v % 2) == 0};
      const auto frame = encode_frame(v, want.telemetry);
      ASSERT_EQ(encode_spi_bitstream(frame, timing, spi), spi.size());
      ASSERT_EQ(encode_pwm_duty(frame, timing, pwm), pwm.size());
      EXPECT_EQ(decode_spi_bitstream(spi, n), want) << "N " << n;
      EXPECT_EQ(decode_pwm_duty(pwm, n), want) << "N " << n;
    }
    // a stuck-high bit, a missing pulse, a wrong length
    const auto frame = encode_frame(1046, false);
    encode_pwm_duty(frame, timing, pwm);
    auto bad = pwm;
    bad[3] = n;
    EXPECT_FALSE(decode_pwm_duty(bad, n));
    bad = pwm;
    bad[5] = 0;
    EXPECT_FALSE(decode_pwm_duty(bad, n));
    encode_spi_bitstream(frame, timing, spi);
    std::vector<std::uint8_t> shorter(spi.begin(), spi.end() - 1);
    EXPECT_FALSE(decode_spi_bitstream(shorter, n));
  }
  // flipping a '0' bit into a '1' (N = 8) fails the CRC
  std::array<std::uint8_t, 16> spi{};
  encode_spi_bitstream(0x82C6, *make_line_timing(8), spi);
  spi[1] = 0xFC;
  EXPECT_FALSE(decode_spi_bitstream(spi, 8));
  // a pulse that goes high again inside its bit is not DShot
  encode_spi_bitstream(0x82C6, *make_line_timing(8), spi);
  spi[1] = 0xE1;
  EXPECT_FALSE(decode_spi_bitstream(spi, 8));
}
