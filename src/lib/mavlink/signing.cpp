// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/signing.hpp"

#include "mavlink/frame.hpp"
#include "mavlink/sha256.hpp"

namespace apflight::mavlink {

std::array<uint8_t, 6> signature_of(const SigningKey& key, const uint8_t* frame,
                                    std::size_t signed_length) {
  Sha256 sha;
  sha.update(key.data(), key.size());
  sha.update(frame, signed_length);
  const Sha256::Digest d = sha.finish();
  return {d[0], d[1], d[2], d[3], d[4], d[5]};
}

std::size_t Signer::sign(uint8_t* frame, std::size_t length, uint64_t now_10us) {
  time_10us_ = now_10us > time_10us_ ? now_10us : time_10us_ + 1;
  frame[length] = link_id_;
  for (int i = 0; i < 6; ++i) frame[length + 1 + i] = static_cast<uint8_t>(time_10us_ >> (8 * i));
  const std::array<uint8_t, 6> s = signature_of(key_, frame, length + 7);
  for (int i = 0; i < 6; ++i) frame[length + 7 + i] = s[i];
  return length + kSignatureBytes;
}

bool SignatureChecker::check(const uint8_t* frame, std::size_t length) {
  if (length < kHeaderBytesV2 + kChecksumBytes + kSignatureBytes) return false;
  const std::size_t sig_at = length - kSignatureBytes;
  const std::array<uint8_t, 6> expected = signature_of(key_, frame, sig_at + 7);
  uint8_t diff = 0;
  for (int i = 0; i < 6; ++i) diff |= static_cast<uint8_t>(expected[i] ^ frame[sig_at + 7 + i]);
  if (diff != 0) return false;
  const uint8_t link_id = frame[sig_at];
  uint64_t t = 0;
  for (int i = 0; i < 6; ++i) t |= static_cast<uint64_t>(frame[sig_at + 1 + i]) << (8 * i);
  const uint8_t system_id = frame[5], component_id = frame[6];
  for (Stream& s : streams_) {
    if (s.used && s.system_id == system_id && s.component_id == component_id &&
        s.link_id == link_id) {
      if (t <= s.last_10us) return false;  // a replay or an old frame
      s.last_10us = t;
      return true;
    }
  }
  Stream& s = streams_[next_victim_];
  next_victim_ = (next_victim_ + 1) % streams_.size();
  s = Stream{system_id, component_id, link_id, true, t};
  return true;
}

}  // namespace apflight::mavlink
