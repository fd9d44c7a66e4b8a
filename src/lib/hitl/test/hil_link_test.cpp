// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/hil_link.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <vector>

#include "mavlink/wait_readable.hpp"

namespace apflight::hitl {
namespace {

TEST(LinkSpec, DeviceUdpAndPty) {
  LinkSpec s;
  std::string err;
  ASSERT_TRUE(parse_link_spec("/dev/ttyUSB0", &s, &err));
  EXPECT_FALSE(s.udp);
  EXPECT_EQ(s.device, "/dev/ttyUSB0");
  ASSERT_TRUE(parse_link_spec("udp:127.0.0.1:14560", &s, &err));
  EXPECT_TRUE(s.udp);
  EXPECT_EQ(s.address, 0x7f000001u);
  EXPECT_EQ(s.port, 14560);
  ASSERT_TRUE(parse_link_spec("pty", &s, &err));
  EXPECT_TRUE(s.pty);
  for (const char* bad : {"", "udp:", "udp:localhost:14560", "udp:127.0.0.1", "udp:127.0.0.1:0",
                          "udp:127.0.0.1:70000", "udp:127.0.0.1:12x"}) {
    EXPECT_FALSE(parse_link_spec(bad, &s, &err)) << bad;
    EXPECT_FALSE(err.empty());
  }
}

// Sends m from one end and polls the other (bounded) until a frame arrives.
template <class Message>
bool deliver(HilLink& from, HilLink& to, const Message& m, Message* out) {
  if (!from.send(m)) return false;
  bool got = false;
  for (int i = 0; i < 100 && !got; ++i) {
    const int fds[] = {to.fd()};
    mavlink::wait_readable(fds, 1, 10'000);
    to.poll(4096, [&](const mavlink::Frame& f) { got = f.decode_as(out) || got; });
  }
  return got;
}

void exchange(HilLink& sim, HilLink& board) {
  mavlink::Heartbeat hb{};
  hb.type = 2;
  mavlink::Heartbeat got{};
  ASSERT_TRUE(deliver(board, sim, hb, &got));  // the board talks first (UDP: the sim learns it)
  EXPECT_EQ(got.type, 2);
  mavlink::HilSensor s{};
  s.time_usec = 42;
  s.zacc = -9.81f;
  mavlink::HilSensor s_got{};
  ASSERT_TRUE(deliver(sim, board, s, &s_got));
  EXPECT_EQ(s_got.time_usec, 42u);
  EXPECT_FLOAT_EQ(s_got.zacc, -9.81f);
  EXPECT_EQ(sim.parser_stats().bad_checksum + board.parser_stats().bad_checksum, 0u);
  EXPECT_GE(sim.stats().frames_out, 1u);
  EXPECT_GE(board.stats().frames_in, 1u);
}

TEST(HilLink, OverAPtyTheSimulatorCreates) {
  HilLink sim, board;
  std::string err;
  ASSERT_TRUE(sim.open("pty", LinkRole::kSimulator, 921600, &err)) << err;
  ASSERT_FALSE(sim.pty_slave().empty());
  ASSERT_TRUE(board.open(sim.pty_slave(), LinkRole::kBoard, 921600, &err)) << err;
  exchange(sim, board);
}

TEST(HilLink, OverLoopbackUdp) {
  HilLink sim, board;
  std::string err;
  // An ephemeral-looking fixed port would collide across parallel runs: find one free.
  uint16_t port = 0;
  for (uint16_t p = 24560; p < 24660 && port == 0; ++p) {
    if (sim.open("udp:127.0.0.1:" + std::to_string(p), LinkRole::kSimulator, 0, &err)) port = p;
  }
  ASSERT_NE(port, 0) << err;
  ASSERT_TRUE(board.open("udp:127.0.0.1:" + std::to_string(port), LinkRole::kBoard, 0, &err));
  exchange(sim, board);
}

TEST(HilLink, TheBoardCannotCreateAPtyAndBadDevicesAreRefused) {
  HilLink l;
  std::string err;
  EXPECT_FALSE(l.open("pty", LinkRole::kBoard, 921600, &err));
  EXPECT_FALSE(l.open("/nonexistent/tty", LinkRole::kBoard, 921600, &err));
  EXPECT_NE(err.find("/nonexistent/tty"), std::string::npos);
  EXPECT_FALSE(l.is_open());
}

TEST(HilLink, GarbageOnTheLineIsCountedNotDelivered) {
  HilLink sim, board;
  std::string err;
  ASSERT_TRUE(sim.open("pty", LinkRole::kSimulator, 921600, &err)) << err;
  ASSERT_TRUE(board.open(sim.pty_slave(), LinkRole::kBoard, 921600, &err)) << err;
  mavlink::HilSensor s{};
  uint8_t frame[mavlink::kMaxFrameBytes];
  const std::size_t n = mavlink::encode_message(s, sim.sender(), nullptr, frame);
  frame[n - 1] ^= 0x55;  // checksum broken
  ASSERT_EQ(::write(sim.fd(), frame, n), static_cast<ssize_t>(n));
  int frames = 0;
  for (int i = 0; i < 20 && board.parser_stats().bad_checksum == 0; ++i) {
    const int fds[] = {board.fd()};
    mavlink::wait_readable(fds, 1, 10'000);
    board.poll(4096, [&](const mavlink::Frame&) { ++frames; });
  }
  EXPECT_EQ(frames, 0);
  EXPECT_EQ(board.parser_stats().bad_checksum, 1u);
}

}  // namespace
}  // namespace apflight::hitl
