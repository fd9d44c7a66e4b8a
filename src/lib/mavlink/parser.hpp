// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// MAVLink 1 and 2 frame parser: bytes in, checked frames out. Every frame is checked against
// the message table (an id apflight does not speak cannot be checked and is dropped), its
// checksum with the message's CRC_EXTRA, and, when a signing key is set, its signature. What
// is dropped is counted by cause. Fixed-size, no allocation; byte-wise so that it serves a
// serial stream as well as UDP datagrams.
#include <cstddef>
#include <cstdint>

#include "mavlink/frame.hpp"

namespace apflight::mavlink {

class SignatureChecker;

struct ParserStats {
  uint32_t frames = 0;           // checked and delivered
  uint32_t bad_checksum = 0;     // checksum (with CRC_EXTRA) wrong
  uint32_t unknown_message = 0;  // id not in the message table
  uint32_t truncated = 0;        // the datagram ended inside a frame
  uint32_t bad_signature = 0;    // signing on: signature wrong or timestamp not newer
  uint32_t unsigned_frame = 0;   // signing on: frame not signed
  uint32_t skipped_bytes = 0;    // bytes outside any frame
  uint32_t dropped() const {
    return bad_checksum + unknown_message + truncated + bad_signature + unsigned_frame;
  }
};

class Parser {
 public:
  // checker: when not null, only frames it accepts are delivered (signing required).
  explicit Parser(SignatureChecker* checker = nullptr) : checker_(checker) {}

  // Feeds one byte; true when it completed a checked frame, then in frame().
  bool push(uint8_t byte);
  // The end of a datagram: a frame still incomplete is counted as truncated and discarded.
  void end_of_datagram();
  const Frame& frame() const { return frame_; }
  const ParserStats& stats() const { return stats_; }

 private:
  std::size_t expected_size() const;
  bool finish();

  SignatureChecker* checker_;
  uint8_t buf_[kMaxFrameBytes]{};
  std::size_t have_ = 0;
  Frame frame_{};
  ParserStats stats_{};
};

}  // namespace apflight::mavlink
