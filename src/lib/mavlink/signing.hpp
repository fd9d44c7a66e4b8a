// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// MAVLink 2 message signing: a 6-byte truncated SHA-256 of a shared 32-byte secret, the frame
// and a 48-bit timestamp (10 us units since 2015-01-01 UTC) that must increase per link stream,
// so that a recorded frame cannot be replayed.
#include <array>
#include <cstddef>
#include <cstdint>

namespace apflight::mavlink {

using SigningKey = std::array<uint8_t, 32>;

// The 6 signature bytes of frame[0 .. signed_length) (header, payload, checksum, link id and
// timestamp: everything before the signature itself).
std::array<uint8_t, 6> signature_of(const SigningKey& key, const uint8_t* frame,
                                    std::size_t signed_length);

// Signs outgoing frames: one link id, a timestamp that never repeats.
class Signer {
 public:
  Signer(const SigningKey& key, uint8_t link_id) : key_(key), link_id_(link_id) {}
  // Appends the 13-byte signature block to frame[0 .. length); now_10us is the current time in
  // signing units. Returns the new length.
  std::size_t sign(uint8_t* frame, std::size_t length, uint64_t now_10us);
  // Moves the clock forward to t (never back: timestamps must keep increasing).
  void advance_to_10us(uint64_t t) {
    if (t > time_10us_) time_10us_ = t;
  }
  uint64_t time_10us() const { return time_10us_; }

 private:
  SigningKey key_;
  uint8_t link_id_;
  uint64_t time_10us_ = 0;  // the next frame's timestamp is past this
};

// Checks incoming signed frames: the signature, and a timestamp newer than the last accepted
// one of the same (system, component, link) stream. A fixed table of streams; when it is full
// the oldest stream is forgotten.
class SignatureChecker {
 public:
  explicit SignatureChecker(const SigningKey& key) : key_(key) {}
  // frame[0 .. length) is a whole signed MAVLink 2 frame.
  bool check(const uint8_t* frame, std::size_t length);

 private:
  struct Stream {
    uint8_t system_id = 0, component_id = 0, link_id = 0;
    bool used = false;
    uint64_t last_10us = 0;
  };
  SigningKey key_;
  std::array<Stream, 16> streams_{};
  std::size_t next_victim_ = 0;
};

}  // namespace apflight::mavlink
