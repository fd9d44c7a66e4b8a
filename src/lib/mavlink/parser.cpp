// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/parser.hpp"

#include <cstring>

#include "mavlink/crc.hpp"
#include "mavlink/signing.hpp"

namespace apflight::mavlink {

// The whole frame's size once its header is in; 0 while it is not yet known.
std::size_t Parser::expected_size() const {
  if (buf_[0] == kStxV1) {
    return have_ >= 2 ? kHeaderBytesV1 + buf_[1] + kChecksumBytes : 0;
  }
  if (have_ < 3) return 0;
  const bool is_signed = (buf_[2] & kIncompatSigned) != 0;
  return kHeaderBytesV2 + buf_[1] + kChecksumBytes + (is_signed ? kSignatureBytes : 0);
}

bool Parser::push(uint8_t byte) {
  if (have_ == 0 && byte != kStxV1 && byte != kStxV2) {
    ++stats_.skipped_bytes;
    return false;
  }
  buf_[have_++] = byte;
  const std::size_t size = expected_size();
  if (size == 0 || have_ < size) return false;
  const bool ok = finish();
  have_ = 0;
  return ok;
}

void Parser::end_of_datagram() {
  if (have_ > 0) ++stats_.truncated;
  have_ = 0;
}

bool Parser::finish() {
  const bool v2 = buf_[0] == kStxV2;
  const std::size_t header = v2 ? kHeaderBytesV2 : kHeaderBytesV1;
  const uint8_t length = buf_[1];
  const uint32_t id = v2 ? static_cast<uint32_t>(buf_[7]) | (static_cast<uint32_t>(buf_[8]) << 8) |
                               (static_cast<uint32_t>(buf_[9]) << 16)
                         : buf_[5];
  const MessageInfo* info = find_message(id);
  if (info == nullptr) {
    ++stats_.unknown_message;
    return false;
  }
  uint16_t crc = crc_accumulate(buf_ + 1, header + length - 1, kCrcInit);
  crc = crc_accumulate(info->crc_extra, crc);
  const std::size_t at = header + length;
  if (buf_[at] != static_cast<uint8_t>(crc) || buf_[at + 1] != static_cast<uint8_t>(crc >> 8)) {
    ++stats_.bad_checksum;
    return false;
  }
  const bool is_signed = v2 && (buf_[2] & kIncompatSigned) != 0;
  if (checker_ != nullptr) {
    if (!is_signed) {
      ++stats_.unsigned_frame;
      return false;
    }
    if (!checker_->check(buf_, at + kChecksumBytes + kSignatureBytes)) {
      ++stats_.bad_signature;
      return false;
    }
  }
  frame_.version = v2 ? 2 : 1;
  frame_.sequence = buf_[v2 ? 4 : 2];
  frame_.system_id = buf_[v2 ? 5 : 3];
  frame_.component_id = buf_[v2 ? 6 : 4];
  frame_.message_id = id;
  frame_.length = length;
  frame_.is_signed = is_signed;
  std::memcpy(frame_.payload, buf_ + header, length);
  ++stats_.frames;
  return true;
}

}  // namespace apflight::mavlink
