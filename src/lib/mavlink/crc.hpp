// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The X.25 (CRC-16/MCRF4XX) checksum MAVLink puts on every frame: initial 0xFFFF, reflected
// polynomial 0x1021, no final XOR; the message's CRC_EXTRA byte is accumulated last.
#include <cstddef>
#include <cstdint>

namespace apflight::mavlink {

inline constexpr uint16_t kCrcInit = 0xFFFF;

constexpr uint16_t crc_accumulate(uint8_t byte, uint16_t crc) {
  uint8_t tmp = static_cast<uint8_t>(byte ^ static_cast<uint8_t>(crc & 0xFF));
  tmp = static_cast<uint8_t>(tmp ^ static_cast<uint8_t>(tmp << 4));
  return static_cast<uint16_t>((crc >> 8) ^ (static_cast<uint16_t>(tmp) << 8) ^
                               (static_cast<uint16_t>(tmp) << 3) ^ (tmp >> 4));
}

constexpr uint16_t crc_accumulate(const uint8_t* data, std::size_t length, uint16_t crc) {
  for (std::size_t i = 0; i < length; ++i) crc = crc_accumulate(data[i], crc);
  return crc;
}

}  // namespace apflight::mavlink
