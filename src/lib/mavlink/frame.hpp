// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// MAVLink framing: encoding a message into a MAVLink 2 frame (optionally signed) and the frame
// layout constants the parser shares. One frame is at most kMaxFrameBytes; nothing allocates.
#include <cstddef>
#include <cstdint>

#include "apflight/mavlink/messages.hpp"

namespace apflight::mavlink {

inline constexpr uint8_t kStxV1 = 0xFE;
inline constexpr uint8_t kStxV2 = 0xFD;
inline constexpr uint8_t kIncompatSigned = 0x01;
inline constexpr std::size_t kHeaderBytesV1 = 6;   // STX .. msgid
inline constexpr std::size_t kHeaderBytesV2 = 10;  // STX .. msgid (3 bytes)
inline constexpr std::size_t kChecksumBytes = 2;
inline constexpr std::size_t kSignatureBytes = 13;  // link id, 48-bit timestamp, 6-byte signature
inline constexpr std::size_t kMaxPayloadBytes = 255;
inline constexpr std::size_t kMaxFrameBytes =
    kHeaderBytesV2 + kMaxPayloadBytes + kChecksumBytes + kSignatureBytes;

// Who sends (this end's system and component id) and the running sequence number.
struct Sender {
  uint8_t system_id = 1;
  uint8_t component_id = 1;
  uint8_t sequence = 0;
};

class Signer;

// A MAVLink 2 frame around payload[0 .. length): trailing zero bytes are cut (MAVLink 2 payload
// truncation, at least one byte kept), the X.25 checksum with crc_extra appended, and the
// signature when signer is not null. Advances sender.sequence. Returns the frame's size; out
// holds at least kMaxFrameBytes.
std::size_t encode_frame(uint32_t message_id, uint8_t crc_extra, const uint8_t* payload,
                         uint8_t length, Sender& sender, Signer* signer, uint8_t* out);

template <class Message>
std::size_t encode_message(const Message& m, Sender& sender, Signer* signer, uint8_t* out) {
  uint8_t payload[Message::kMaxLength];
  const uint8_t length = encode(m, payload);
  return encode_frame(Message::kId, Message::kCrcExtra, payload, length, sender, signer, out);
}

// A received, checked frame.
struct Frame {
  uint8_t version = 2;
  uint8_t sequence = 0;
  uint8_t system_id = 0;
  uint8_t component_id = 0;
  uint32_t message_id = 0;
  uint8_t length = 0;
  bool is_signed = false;
  uint8_t payload[kMaxPayloadBytes]{};

  // Decodes the payload as Message; false if the frame carries another message.
  template <class Message>
  bool decode_as(Message* m) const {
    if (message_id != Message::kId) return false;
    decode(payload, length, m);
    return true;
  }
};

// A checked frame as wire bytes again (MAVLink 2, unsigned; its sender, sequence and payload
// kept), for a link's driver to hand on to the module that speaks the protocol. 0 for an id this
// build does not speak (the parser drops those anyway). out holds at least kMaxFrameBytes.
std::size_t reencode_frame(const Frame& f, uint8_t* out);

}  // namespace apflight::mavlink
