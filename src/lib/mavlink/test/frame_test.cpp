// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <string>

#include "mavlink/crc.hpp"
#include "mavlink/frame.hpp"
#include "mavlink/parser.hpp"
#include "mavlink/sha256.hpp"
#include "mavlink/signing.hpp"

using namespace apflight::mavlink;

namespace {

std::size_t heartbeat_frame(uint8_t* out, Sender& s, Signer* signer = nullptr) {
  Heartbeat hb;
  hb.type = 20;
  hb.custom_mode = 0x01020304;
  hb.mavlink_version = 3;
  return encode_message(hb, s, signer, out);
}

int feed(Parser& p, const uint8_t* data, std::size_t n) {
  int frames = 0;
  for (std::size_t i = 0; i < n; ++i) frames += p.push(data[i]);
  p.end_of_datagram();
  return frames;
}

// A MAVLink 1 HEARTBEAT of a ground station (type 6, sequence 5, system 255, component 190),
// built by hand: STX 0xFE, len, seq, sys, comp, msgid, payload, CRC.
std::array<uint8_t, 6 + 9 + 2> gcs_heartbeat_v1() {
  std::array<uint8_t, 6 + 9 + 2> f = {kStxV1, 9, 5, 255, 190, 0};
  Heartbeat hb;
  hb.type = 6;
  hb.mavlink_version = 3;
  encode(hb, f.data() + 6);
  uint16_t crc = crc_accumulate(f.data() + 1, 5 + 9, kCrcInit);
  crc = crc_accumulate(Heartbeat::kCrcExtra, crc);
  f[15] = static_cast<uint8_t>(crc);
  f[16] = static_cast<uint8_t>(crc >> 8);
  return f;
}

std::string hex(const Sha256::Digest& d) {
  static const char* k = "0123456789abcdef";
  std::string s;
  for (uint8_t b : d) {
    s += k[b >> 4];
    s += k[b & 15];
  }
  return s;
}

}  // namespace

TEST(MavlinkCrc, MatchesTheX25CheckValue) {
  const char* text = "123456789";  // CRC-16/MCRF4XX check value 0x6F91
  EXPECT_EQ(crc_accumulate(reinterpret_cast<const uint8_t*>(text), 9, kCrcInit), 0x6F91);
}

TEST(MavlinkSha256, MatchesFips180Vectors) {
  Sha256 sha;
  sha.update(reinterpret_cast<const uint8_t*>("abc"), 3);
  EXPECT_EQ(hex(sha.finish()), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const char* two_blocks = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  sha.update(reinterpret_cast<const uint8_t*>(two_blocks), std::strlen(two_blocks));
  EXPECT_EQ(hex(sha.finish()), "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(MavlinkFrame, EncodesV2HeaderTruncatesZerosAndParsesBack) {
  uint8_t buf[kMaxFrameBytes];
  Sender s{42, 1, 7};
  const std::size_t n = heartbeat_frame(buf, s);
  // custom_mode (4 bytes) and type come first on the wire; the trailing zeros after
  // mavlink_version=3 are none, so all 9 bytes stay.
  ASSERT_EQ(n, kHeaderBytesV2 + 9 + kChecksumBytes);
  EXPECT_EQ(buf[0], kStxV2);
  EXPECT_EQ(buf[1], 9);
  EXPECT_EQ(buf[4], 7);   // sequence
  EXPECT_EQ(buf[5], 42);  // system id
  EXPECT_EQ(buf[10], 0x04);
  EXPECT_EQ(s.sequence, 8);
  Parser p;
  ASSERT_EQ(feed(p, buf, n), 1);
  Heartbeat back;
  ASSERT_TRUE(p.frame().decode_as(&back));
  EXPECT_EQ(back.custom_mode, 0x01020304u);
  EXPECT_EQ(back.type, 20);
  EXPECT_EQ(p.frame().system_id, 42);

  CommandAck ack;  // extensions all zero: cut down to the base fields' bytes at most
  ack.command = 400;
  const std::size_t m = encode_message(ack, s, nullptr, buf);
  EXPECT_EQ(buf[1], 2);  // result 0 and the zero extensions cut
  ASSERT_EQ(feed(p, buf, m), 1);
  CommandAck ack_back;
  ASSERT_TRUE(p.frame().decode_as(&ack_back));
  EXPECT_EQ(ack_back.command, 400);
  EXPECT_EQ(ack_back.result, 0);
}

TEST(MavlinkFrame, ReencodedFrameIsTheBytesThatWereParsed) {
  uint8_t buf[kMaxFrameBytes];
  Sender s{255, 190, 41};
  CommandLong c;
  c.command = 400;
  c.param1 = 1.0f;
  c.target_system = 1;
  const std::size_t n = encode_message(c, s, nullptr, buf);
  Parser p;
  ASSERT_EQ(feed(p, buf, n), 1);
  uint8_t again[kMaxFrameBytes];
  ASSERT_EQ(reencode_frame(p.frame(), again), n);
  EXPECT_EQ(std::memcmp(buf, again, n), 0);  // sender, sequence, payload and checksum kept
  // A MAVLink 1 frame comes out as MAVLink 2 with the same content, and parses back.
  const auto v1 = gcs_heartbeat_v1();
  ASSERT_EQ(feed(p, v1.data(), v1.size()), 1);
  const std::size_t m = reencode_frame(p.frame(), again);
  ASSERT_GT(m, 0u);
  EXPECT_EQ(again[0], kStxV2);
  ASSERT_EQ(feed(p, again, m), 1);
  Heartbeat back;
  ASSERT_TRUE(p.frame().decode_as(&back));
  EXPECT_EQ(back.type, 6);
  EXPECT_EQ(p.frame().sequence, 5);
  EXPECT_EQ(p.frame().system_id, 255);
  Frame unknown;
  unknown.message_id = 9999;
  EXPECT_EQ(reencode_frame(unknown, again), 0u);
}

TEST(MavlinkParser, CountsBadChecksumTruncationUnknownIdsAndGarbage) {
  uint8_t buf[kMaxFrameBytes];
  Sender s;
  const std::size_t n = heartbeat_frame(buf, s);
  Parser p;
  buf[12] ^= 0x40;  // a payload bit
  EXPECT_EQ(feed(p, buf, n), 0);
  EXPECT_EQ(p.stats().bad_checksum, 1u);
  buf[12] ^= 0x40;
  EXPECT_EQ(feed(p, buf, n - 3), 0);
  EXPECT_EQ(p.stats().truncated, 1u);
  uint8_t unknown[kMaxFrameBytes];
  const uint8_t payload[3] = {1, 2, 3};
  const std::size_t u = encode_frame(9999, 0, payload, 3, s, nullptr, unknown);
  EXPECT_EQ(feed(p, unknown, u), 0);
  EXPECT_EQ(p.stats().unknown_message, 1u);
  const uint8_t junk[5] = {1, 2, 3, 4, 5};
  EXPECT_EQ(feed(p, junk, 5), 0);
  EXPECT_EQ(p.stats().skipped_bytes, 5u);
  // After all that the parser still takes a good frame, also two in one datagram.
  uint8_t two[2 * kMaxFrameBytes];
  const std::size_t a = heartbeat_frame(two, s);
  const std::size_t b = heartbeat_frame(two + a, s);
  EXPECT_EQ(feed(p, two, a + b), 2);
  EXPECT_EQ(p.stats().frames, 2u);
  EXPECT_EQ(p.stats().dropped(), 3u);
}

TEST(MavlinkParser, AcceptsMavlink1Frames) {
  const auto f = gcs_heartbeat_v1();
  Parser p;
  ASSERT_EQ(feed(p, f.data(), f.size()), 1);
  EXPECT_EQ(p.frame().version, 1);
  EXPECT_EQ(p.frame().system_id, 255);
  Heartbeat back;
  ASSERT_TRUE(p.frame().decode_as(&back));
  EXPECT_EQ(back.type, 6);
}

TEST(MavlinkSigning, SignedFramesPassAndForgedUnsignedOrReplayedOnesDoNot) {
  SigningKey key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(i * 7 + 1);
  Signer signer(key, 3);
  signer.advance_to_10us(1000);
  SignatureChecker checker(key);
  Parser p(&checker);
  uint8_t buf[kMaxFrameBytes];
  Sender s;
  const std::size_t n = heartbeat_frame(buf, s, &signer);
  ASSERT_EQ(n, kHeaderBytesV2 + 9 + kChecksumBytes + kSignatureBytes);
  EXPECT_EQ(buf[2] & kIncompatSigned, kIncompatSigned);
  EXPECT_EQ(feed(p, buf, n), 1);
  EXPECT_TRUE(p.frame().is_signed);
  EXPECT_EQ(feed(p, buf, n), 0);  // the same frame again: a replay
  EXPECT_EQ(p.stats().bad_signature, 1u);
  const std::size_t next = heartbeat_frame(buf, s, &signer);
  buf[next - 1] ^= 1;  // a forged signature byte
  EXPECT_EQ(feed(p, buf, next), 0);
  EXPECT_EQ(p.stats().bad_signature, 2u);
  const std::size_t plain = heartbeat_frame(buf, s);
  EXPECT_EQ(feed(p, buf, plain), 0);
  EXPECT_EQ(p.stats().unsigned_frame, 1u);
  SigningKey other = key;
  other[0] ^= 1;
  Signer wrong(other, 3);
  wrong.advance_to_10us(5000);
  const std::size_t w = heartbeat_frame(buf, s, &wrong);
  EXPECT_EQ(feed(p, buf, w), 0);
  EXPECT_EQ(p.stats().bad_signature, 3u);
}
