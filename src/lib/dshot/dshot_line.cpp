// SPDX-License-Identifier: BSD-3-Clause
#include "dshot/dshot_line.hpp"

namespace apflight::dshot {
namespace {

bool frame_bit(std::uint16_t frame, int i) {
  return ((frame >> (kFrameBits - 1 - i)) & 1u) != 0;
}

// Classifies one bit from its high time; nullopt for a pulse that is not a valid DShot bit
// (never high, or high for the whole period).
std::optional<bool> classify(std::uint32_t high_ticks, std::uint16_t ticks_per_bit) {
  if (high_ticks == 0 || high_ticks >= ticks_per_bit) return std::nullopt;
  return 2u * high_ticks > ticks_per_bit;
}

std::optional<DecodedFrame> decode_bits(const bool (&bits)[kFrameBits]) {
  std::uint16_t frame = 0;
  for (int i = 0; i < kFrameBits; ++i)
    frame = static_cast<std::uint16_t>((frame << 1) | (bits[i] ? 1u : 0u));
  return decode_frame(frame);
}

}  // namespace

std::optional<LineTiming> make_line_timing(std::uint16_t ticks_per_bit) {
  if (ticks_per_bit < kMinTicksPerBit || ticks_per_bit > kMaxTicksPerBit) return std::nullopt;
  const std::uint32_t n = ticks_per_bit;
  LineTiming t;
  t.ticks_per_bit = ticks_per_bit;
  t.one_high_ticks = static_cast<std::uint16_t>((3u * n + 2u) / 4u);   // round(3N/4)
  t.zero_high_ticks = static_cast<std::uint16_t>((3u * n + 4u) / 8u);  // round(3N/8)
  return t;
}

std::size_t encode_pwm_duty(std::uint16_t frame, const LineTiming& timing,
                            std::span<std::uint16_t> out) {
  if (out.size() < kPwmSlotsPerFrame || timing.ticks_per_bit < kMinTicksPerBit) return 0;
  for (int i = 0; i < kFrameBits; ++i)
    out[i] = frame_bit(frame, i) ? timing.one_high_ticks : timing.zero_high_ticks;
  for (std::size_t i = kFrameBits; i < kPwmSlotsPerFrame; ++i) out[i] = 0;
  return kPwmSlotsPerFrame;
}

std::size_t encode_spi_bitstream(std::uint16_t frame, const LineTiming& timing,
                                 std::span<std::uint8_t> out) {
  const std::size_t n = timing.ticks_per_bit;
  const std::size_t bytes = 2 * n;  // 16 N bits
  if (n < kMinTicksPerBit || out.size() < bytes) return 0;
  for (std::size_t i = 0; i < bytes; ++i) out[i] = 0;
  std::size_t sample = 0;
  for (int i = 0; i < kFrameBits; ++i) {
    const std::size_t high = frame_bit(frame, i) ? timing.one_high_ticks : timing.zero_high_ticks;
    for (std::size_t k = 0; k < high; ++k) {
      const std::size_t s = sample + k;
      out[s / 8] = static_cast<std::uint8_t>(out[s / 8] | (0x80u >> (s % 8)));
    }
    sample += n;
  }
  return bytes;
}

std::optional<DecodedFrame> decode_pwm_duty(std::span<const std::uint16_t> duty,
                                            std::uint16_t ticks_per_bit) {
  if (duty.size() < static_cast<std::size_t>(kFrameBits) || ticks_per_bit < kMinTicksPerBit)
    return std::nullopt;
  bool bits[kFrameBits];
  for (int i = 0; i < kFrameBits; ++i) {
    const auto b = classify(duty[i], ticks_per_bit);
    if (!b) return std::nullopt;
    bits[i] = *b;
  }
  return decode_bits(bits);
}

std::optional<DecodedFrame> decode_spi_bitstream(std::span<const std::uint8_t> bytes,
                                                 std::uint16_t ticks_per_bit) {
  const std::size_t n = ticks_per_bit;
  if (n < kMinTicksPerBit || n > kMaxTicksPerBit || bytes.size() != 2 * n) return std::nullopt;
  bool bits[kFrameBits];
  for (int i = 0; i < kFrameBits; ++i) {
    // A valid bit is one high run from its start: count it and require the rest low.
    std::uint32_t high = 0;
    bool seen_low = false;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t s = i * n + k;
      const bool level = (bytes[s / 8] & (0x80u >> (s % 8))) != 0;
      if (level && seen_low) return std::nullopt;  // glitch: high again after going low
      if (level)
        ++high;
      else
        seen_low = true;
    }
    const auto b = classify(high, ticks_per_bit);
    if (!b) return std::nullopt;
    bits[i] = *b;
  }
  return decode_bits(bits);
}

}  // namespace apflight::dshot
