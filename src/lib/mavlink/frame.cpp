// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/frame.hpp"

#include <cstring>

#include "apflight/mavlink/messages.hpp"
#include "mavlink/crc.hpp"
#include "mavlink/signing.hpp"

namespace apflight::mavlink {

std::size_t encode_frame(uint32_t message_id, uint8_t crc_extra, const uint8_t* payload,
                         uint8_t length, Sender& sender, Signer* signer, uint8_t* out) {
  while (length > 1 && payload[length - 1] == 0) --length;
  out[0] = kStxV2;
  out[1] = length;
  out[2] = signer != nullptr ? kIncompatSigned : 0;
  out[3] = 0;
  out[4] = sender.sequence++;
  out[5] = sender.system_id;
  out[6] = sender.component_id;
  out[7] = static_cast<uint8_t>(message_id);
  out[8] = static_cast<uint8_t>(message_id >> 8);
  out[9] = static_cast<uint8_t>(message_id >> 16);
  std::memcpy(out + kHeaderBytesV2, payload, length);
  std::size_t n = kHeaderBytesV2 + length;
  uint16_t crc = crc_accumulate(out + 1, n - 1, kCrcInit);
  crc = crc_accumulate(crc_extra, crc);
  out[n++] = static_cast<uint8_t>(crc);
  out[n++] = static_cast<uint8_t>(crc >> 8);
  return signer != nullptr ? signer->sign(out, n, signer->time_10us() + 1) : n;
}

std::size_t reencode_frame(const Frame& f, uint8_t* out) {
  const MessageInfo* info = find_message(f.message_id);
  if (info == nullptr) return 0;
  Sender as_sent{f.system_id, f.component_id, f.sequence};
  return encode_frame(f.message_id, info->crc_extra, f.payload, f.length, as_sent, nullptr, out);
}

}  // namespace apflight::mavlink
