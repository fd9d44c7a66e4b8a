// SPDX-License-Identifier: BSD-3-Clause
// Fuzz target: the MAVLink parser on arbitrary datagrams (the bytes a ground station, or anyone
// on the network, may send). Properties: no crash; every delivered frame is a message of the
// table and counted; a delivered frame, encoded again, parses back to the same payload (less
// trailing zeros, which MAVLink 2 truncates).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "mavlink/frame.hpp"
#include "mavlink/parser.hpp"

namespace {

void check_roundtrip(const apflight::mavlink::Frame& f) {
  using namespace apflight::mavlink;
  const MessageInfo* info = find_message(f.message_id);
  if (info == nullptr) std::abort();
  uint8_t out[kMaxFrameBytes];
  Sender s;
  const std::size_t n =
      encode_frame(f.message_id, info->crc_extra, f.payload, f.length, s, nullptr, out);
  Parser again;
  bool got = false;
  for (std::size_t i = 0; i < n; ++i) got = again.push(out[i]);
  if (!got) std::abort();
  const Frame& g = again.frame();
  if (g.message_id != f.message_id || g.length > f.length) std::abort();
  if (std::memcmp(g.payload, f.payload, g.length) != 0) std::abort();
  for (std::size_t i = g.length; i < f.length; ++i) {
    if (f.payload[i] != 0) std::abort();  // only trailing zeros may be cut
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  apflight::mavlink::Parser p;
  uint32_t delivered = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (p.push(data[i])) {
      ++delivered;
      check_roundtrip(p.frame());
    }
  }
  p.end_of_datagram();
  if (p.stats().frames != delivered) std::abort();
  return 0;
}
