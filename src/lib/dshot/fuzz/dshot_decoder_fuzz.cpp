// SPDX-License-Identifier: BSD-3-Clause
// Fuzz target: the DShot decoders (the SITL plant's side of the motor line).
// Input: byte 0 = ticks per bit, byte 1 selects the decoder, the rest is the frame word, the
// PWM duty buffer (little-endian uint16) or the SPI bit stream.
// Property: a decoder either rejects the input or returns a frame that encodes (with the same
// line timing) back to a buffer the decoder reads as the same frame.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "dshot/dshot_line.hpp"

namespace {
using namespace apflight::dshot;

void check_frame_word(uint16_t word) {
  const auto d = decode_frame(word);
  if (d && encode_frame(d->value, d->telemetry) != word) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const uint16_t ticks = data[0];
  const uint8_t mode = data[1] % 3;
  const uint8_t* body = data + 2;
  const std::size_t n = size - 2;
  if (mode == 0) {
    if (n >= 2) check_frame_word(static_cast<uint16_t>(body[0] | (body[1] << 8)));
    return 0;
  }
  const auto timing = make_line_timing(ticks);
  if (mode == 1) {
    std::vector<uint16_t> duty(n / 2);
    for (std::size_t i = 0; i < duty.size(); ++i)
      duty[i] = static_cast<uint16_t>(body[2 * i] | (body[2 * i + 1] << 8));
    const auto d = decode_pwm_duty(duty, ticks);
    if (!d) return 0;
    if (!timing) std::abort();  // decoded with an invalid timing
    std::vector<uint16_t> again(kPwmSlotsPerFrame);
    if (encode_pwm_duty(encode_frame(d->value, d->telemetry), *timing, again) == 0) std::abort();
    const auto d2 = decode_pwm_duty(again, ticks);
    if (!d2 || !(*d2 == *d)) std::abort();
    return 0;
  }
  const std::vector<uint8_t> bytes(body, body + n);
  const auto d = decode_spi_bitstream(bytes, ticks);
  if (!d) return 0;
  if (!timing) std::abort();
  std::vector<uint8_t> again(2u * ticks);
  if (encode_spi_bitstream(encode_frame(d->value, d->telemetry), *timing, again) == 0) std::abort();
  const auto d2 = decode_spi_bitstream(again, ticks);
  if (!d2 || !(*d2 == *d)) std::abort();
  return 0;
}
