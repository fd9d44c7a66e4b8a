// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Bit-level line encoding of DShot600 for DMA backends, and the matching decoders for the SITL
// plant.
//
// Timing model: bit period T = 1 / 600 kHz = 1.667 us. Every bit starts with the line high; a
// '1' stays high for 1.25 us (3/4 T), a '0' for 0.625 us (3/8 T); the rest of the period is
// low. Frames are 16 bits, MSB first; between frames the line is held low.
//
// The backend clocks the line with N ticks per bit (timer-PWM DMA: N timer counts per PWM
// period at 600 kHz, i.e. timer clock 600 kHz * N; SPI: MOSI at 600 kHz * N bit/s, N SPI bits
// per DShot bit). High times are rounded to whole ticks:
//   one_high  = round(3 N / 4),   zero_high = round(3 N / 8)    (halves round up)
// e.g. N = 8: 6 / 3 ticks (1.25 / 0.625 us, exact); N = 20: 15 / 8 ticks (1.25 / 0.667 us).
// N must be >= 3 so that a '1' has a low part and differs from a '0'.
//
//  * PWM duty buffer: 16 compare values (high ticks per bit) followed by kPwmGapSlots zeros
//    (line low for two bit periods, so the timer ends the frame low and the ESC sees the gap).
//  * SPI bit stream: the 16 N line samples packed MSB first into exactly 2 N bytes.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "dshot/dshot_frame.hpp"

namespace apflight::dshot {

inline constexpr double kBitRateHz = 600e3;
inline constexpr int kFrameBits = 16;
inline constexpr std::size_t kPwmGapSlots = 2;
inline constexpr std::size_t kPwmSlotsPerFrame = kFrameBits + kPwmGapSlots;
inline constexpr std::uint16_t kMinTicksPerBit = 3;
inline constexpr std::uint16_t kMaxTicksPerBit = 1024;

struct LineTiming {
  std::uint16_t ticks_per_bit = 0;
  std::uint16_t one_high_ticks = 0;
  std::uint16_t zero_high_ticks = 0;
  double tick_ns() const { return 1e9 / (kBitRateHz * ticks_per_bit); }
};

// nullopt if ticks_per_bit is outside [kMinTicksPerBit, kMaxTicksPerBit].
std::optional<LineTiming> make_line_timing(std::uint16_t ticks_per_bit);

// Returns the number of slots written (kPwmSlotsPerFrame), or 0 if `out` is too small.
std::size_t encode_pwm_duty(std::uint16_t frame, const LineTiming& timing,
                            std::span<std::uint16_t> out);

// Returns the number of bytes written (2 * ticks_per_bit), or 0 if `out` is too small.
std::size_t encode_spi_bitstream(std::uint16_t frame, const LineTiming& timing,
                                 std::span<std::uint8_t> out);

// Decoders (SITL plant side): a bit is '1' when its high time exceeds half the bit period.
// They reject malformed input (wrong length, a bit with no high or no low part, bad CRC).
std::optional<DecodedFrame> decode_pwm_duty(std::span<const std::uint16_t> duty,
                                            std::uint16_t ticks_per_bit);
std::optional<DecodedFrame> decode_spi_bitstream(std::span<const std::uint8_t> bytes,
                                                 std::uint16_t ticks_per_bit);

}  // namespace apflight::dshot
