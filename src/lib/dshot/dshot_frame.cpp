// SPDX-License-Identifier: BSD-3-Clause
#include "dshot/dshot_frame.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::dshot {

std::uint16_t crc4(std::uint16_t v) {
  return static_cast<std::uint16_t>((v ^ (v >> 4) ^ (v >> 8)) & 0xFu);
}

std::uint16_t encode_frame(std::uint16_t value, bool telemetry) {
  const auto v11 = std::min<std::uint16_t>(value, kValueThrottleMax);
  const auto word = static_cast<std::uint16_t>((v11 << 1) | (telemetry ? 1u : 0u));
  return static_cast<std::uint16_t>((word << 4) | crc4(word));
}

std::optional<DecodedFrame> decode_frame(std::uint16_t frame) {
  const auto word = static_cast<std::uint16_t>(frame >> 4);
  if (crc4(word) != (frame & 0xFu)) return std::nullopt;
  return DecodedFrame{static_cast<std::uint16_t>(word >> 1), (word & 1u) != 0};
}

std::uint16_t throttle_to_value(double throttle_0_1) {
  if (!std::isfinite(throttle_0_1)) return kValueThrottleMin;
  const double t = std::clamp(throttle_0_1, 0.0, 1.0);
  const double span = kValueThrottleMax - kValueThrottleMin;
  return static_cast<std::uint16_t>(kValueThrottleMin + std::lround(t * span));
}

double value_to_throttle(std::uint16_t value) {
  if (value < kValueThrottleMin) return 0.0;
  const auto v = std::min(value, kValueThrottleMax);
  return static_cast<double>(v - kValueThrottleMin) / (kValueThrottleMax - kValueThrottleMin);
}

}  // namespace apflight::dshot
