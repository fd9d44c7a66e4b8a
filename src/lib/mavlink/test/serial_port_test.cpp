// SPDX-License-Identifier: BSD-3-Clause
// The serial link on a pseudo-terminal pair: the port on the slave side, the test on the master.
#include "mavlink/serial_port.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <string>

#include "mavlink/wait_readable.hpp"
#include "tests/support/pty_pair.hpp"

using namespace apflight::mavlink;

namespace {

using Pty = apflight::test_support::PtyPair;

// Reads from fd until n bytes or 2 s.
std::string read_n(int fd, std::size_t n) {
  std::string got;
  for (int i = 0; i < 200 && got.size() < n; ++i) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 10) <= 0) continue;
    char buf[256];
    const ssize_t k = ::read(fd, buf, sizeof(buf));
    if (k > 0) got.append(buf, static_cast<std::size_t>(k));
  }
  return got;
}

}  // namespace

TEST(MavlinkSerialPort, RawBytesBothWaysOnAPty) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  SerialPort port;
  std::string err;
  ASSERT_TRUE(port.open(pty.slave(), 57600, &err)) << err;
  uint8_t buf[64];
  EXPECT_EQ(port.read(buf, sizeof(buf)), -1);  // nothing waiting: no block
  // Raw mode: bytes a terminal would translate (CR, NUL, XON/XOFF, ^C) pass unchanged.
  const uint8_t frame[] = {0xFD, 0x09, 0x00, '\r', '\n', 0x11, 0x13, 0x03, 0x00, 0x7F};
  ASSERT_TRUE(port.write(frame, sizeof(frame)));
  EXPECT_EQ(read_n(pty.master(), sizeof(frame)),
            std::string(reinterpret_cast<const char*>(frame), sizeof(frame)));
  ASSERT_EQ(::write(pty.master(), frame, sizeof(frame)), static_cast<ssize_t>(sizeof(frame)));
  const int fds[] = {-1, port.fd()};
  wait_readable(fds, 2, 2'000'000);
  std::string got;
  for (int i = 0; i < 200 && got.size() < sizeof(frame); ++i) {
    const int n = port.read(buf, sizeof(buf));
    if (n > 0) {
      got.append(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(n));
    } else {
      wait_readable(fds, 2, 10'000);
    }
  }
  EXPECT_EQ(got, std::string(reinterpret_cast<const char*>(frame), sizeof(frame)));
}

TEST(MavlinkSerialPort, BadDeviceOrBaudRateIsAClearError) {
  SerialPort port;
  std::string err;
  EXPECT_FALSE(port.open("/nonexistent/ttyRADIO", 57600, &err));
  EXPECT_NE(err.find("/nonexistent/ttyRADIO: No such file or directory"), std::string::npos) << err;
  Pty pty;
  ASSERT_TRUE(pty.ok());
  EXPECT_FALSE(port.open(pty.slave(), 57601, &err));
  EXPECT_NE(err.find("unsupported baud rate 57601"), std::string::npos) << err;
  EXPECT_FALSE(SerialPort::supported_baud(0));
  EXPECT_TRUE(SerialPort::supported_baud(921600));
  // A file is not a serial device.
  char path[] = "/tmp/apflight_serial_XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  EXPECT_FALSE(port.open(path, 57600, &err));
  EXPECT_NE(err.find("not a serial device"), std::string::npos) << err;
  ::close(fd);
  ::unlink(path);
  EXPECT_FALSE(port.is_open());
  EXPECT_FALSE(port.write(reinterpret_cast<const uint8_t*>("x"), 1));
}
