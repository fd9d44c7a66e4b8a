// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// DShot frame (16 bits, MSB first on the wire):
//   bits 15..5  value      11 bits: 0 = motor stop / disarmed, 1..47 = ESC commands,
//                                   48..2047 = throttle (2000 steps)
//   bit  4      telemetry  request a telemetry reply from the ESC
//   bits 3..0   crc        (v ^ (v >> 4) ^ (v >> 8)) & 0xF, v = (value << 1) | telemetry
// Plain (non-bidirectional) DShot: bidirectional DShot inverts the CRC and the line, which
// this file does not implement.
#include <cstdint>
#include <optional>

namespace apflight::dshot {

inline constexpr std::uint16_t kValueStop = 0;
inline constexpr std::uint16_t kValueCommandMax = 47;
inline constexpr std::uint16_t kValueThrottleMin = 48;
inline constexpr std::uint16_t kValueThrottleMax = 2047;

struct DecodedFrame {
  std::uint16_t value = 0;  // 0..2047
  bool telemetry = false;
  bool operator==(const DecodedFrame&) const = default;
};

// CRC nibble of the 12-bit word (value << 1) | telemetry.
std::uint16_t crc4(std::uint16_t value_and_telemetry_12bit);

// value is clamped to 0..2047 (values above are not representable).
std::uint16_t encode_frame(std::uint16_t value, bool telemetry);

// nullopt when the CRC does not match.
std::optional<DecodedFrame> decode_frame(std::uint16_t frame);

// Throttle 0..1 -> 48..2047 (rounded to nearest); non-finite -> 48. Clamped.
std::uint16_t throttle_to_value(double throttle_0_1);
// 48..2047 -> 0..1; values below 48 (stop, commands) give 0.
double value_to_throttle(std::uint16_t value);

}  // namespace apflight::dshot
