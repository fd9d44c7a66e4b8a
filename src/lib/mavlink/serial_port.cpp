// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/serial_port.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace apflight::mavlink {

namespace {

struct BaudCode {
  int32_t baud;
  speed_t code;
};
constexpr BaudCode kBauds[] = {{9600, B9600},     {19200, B19200},   {38400, B38400},
                               {57600, B57600},   {115200, B115200}, {230400, B230400},
                               {460800, B460800}, {921600, B921600}};

bool baud_code(int32_t baud, speed_t* code) {
  for (const BaudCode& b : kBauds) {
    if (b.baud == baud) {
      *code = b.code;
      return true;
    }
  }
  return false;
}

}  // namespace

bool SerialPort::supported_baud(int32_t baud) {
  speed_t code{};
  return baud_code(baud, &code);
}

bool SerialPort::open(const std::string& device, int32_t baud, std::string* error) {
  close();
  speed_t code{};
  if (!baud_code(baud, &code)) {
    if (error) *error = device + ": unsupported baud rate " + std::to_string(baud);
    return false;
  }
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    if (error) *error = device + ": " + std::strerror(errno);
    return false;
  }
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    if (error) *error = device + ": not a serial device (" + std::strerror(errno) + ")";
    close();
    return false;
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::cfsetispeed(&t, code) != 0 || ::cfsetospeed(&t, code) != 0 ||
      ::tcsetattr(fd_, TCSANOW, &t) != 0) {
    if (error) *error = device + ": cannot configure: " + std::strerror(errno);
    close();
    return false;
  }
  ::tcflush(fd_, TCIOFLUSH);
  return true;
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

int SerialPort::read(uint8_t* buf, std::size_t capacity) {
  if (fd_ < 0) return -1;
  const ssize_t n = ::read(fd_, buf, capacity);
  return n > 0 ? static_cast<int>(n) : -1;
}

bool SerialPort::write(const uint8_t* data, std::size_t size) {
  if (fd_ < 0) return false;
  return ::write(fd_, data, size) == static_cast<ssize_t>(size);
}

}  // namespace apflight::mavlink
