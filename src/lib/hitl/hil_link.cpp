// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/hil_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace apflight::hitl {

bool parse_link_spec(const std::string& text, LinkSpec* spec, std::string* error) {
  *spec = LinkSpec{};
  if (text.empty()) {
    *error = "empty HITL link (expected a serial device or udp:HOST:PORT)";
    return false;
  }
  if (text == "pty") {
    spec->pty = true;
    return true;
  }
  if (text.rfind("udp:", 0) != 0) {
    spec->device = text;
    return true;
  }
  const std::string rest = text.substr(4);
  const std::size_t colon = rest.rfind(':');
  const std::string host = colon == std::string::npos ? "" : rest.substr(0, colon);
  const std::string port = colon == std::string::npos ? "" : rest.substr(colon + 1);
  in_addr a{};
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (host.empty() || inet_pton(AF_INET, host.c_str(), &a) != 1 || port.empty() || *end != '\0' ||
      p < 1 || p > 65535) {
    *error = "bad HITL link '" + text + "': expected udp:HOST:PORT (IPv4 address, port 1-65535)";
    return false;
  }
  spec->udp = true;
  spec->address = ntohl(a.s_addr);
  spec->port = static_cast<uint16_t>(p);
  return true;
}

bool HilLink::open(const std::string& spec_text, LinkRole role, int32_t baud, std::string* error) {
  close();
  if (!parse_link_spec(spec_text, &spec_, error)) return false;
  role_ = role;
  if (spec_.pty) {
    if (role != LinkRole::kSimulator) {
      *error = "a pty link is created by the simulator; the board opens its slave device";
      return false;
    }
    return open_pty(error);
  }
  if (!spec_.udp) return serial_.open(spec_.device, baud, error);
  // The simulator listens on PORT; the board sends there from an ephemeral port.
  if (!udp_.open(role == LinkRole::kSimulator ? spec_.port : 0, error)) return false;
  if (role == LinkRole::kBoard) peer_ = {spec_.address, spec_.port};
  return true;
}

// The master side of a new pty, raw from the start: before the board opens the slave, bytes
// written must not be echoed or translated by the line discipline.
bool HilLink::open_pty(std::string* error) {
  pty_master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  termios t{};
  if (pty_master_ < 0 || grantpt(pty_master_) != 0 || unlockpt(pty_master_) != 0 ||
      tcgetattr(pty_master_, &t) != 0) {
    *error = std::string("cannot create a pty: ") + std::strerror(errno);
    close();
    return false;
  }
  cfmakeraw(&t);
  if (tcsetattr(pty_master_, TCSANOW, &t) != 0) {
    *error = std::string("cannot make the pty raw: ") + std::strerror(errno);
    close();
    return false;
  }
  pty_slave_ = ptsname(pty_master_);
  return true;
}

int HilLink::fd() const {
  if (pty_master_ >= 0) return pty_master_;
  return serial_.is_open() ? serial_.fd() : udp_.fd();
}

void HilLink::close() {
  if (pty_master_ >= 0) ::close(pty_master_);
  pty_master_ = -1;
  pty_slave_.clear();
  serial_.close();
  udp_.close();
  peer_ = {};
}

int HilLink::read_chunk() {
  if (pty_master_ >= 0 || serial_.is_open()) {
    // A pty master reads EIO while no board holds the slave open: nothing waiting.
    const int n = pty_master_ >= 0 ? static_cast<int>(::read(pty_master_, buf_, sizeof(buf_)))
                                   : serial_.read(buf_, sizeof(buf_));
    if (n > 0) stats_.bytes_in += static_cast<uint64_t>(n);
    return n;
  }
  mavlink::UdpEndpoint from{};
  const int n = udp_.receive(buf_, sizeof(buf_), &from);
  if (n <= 0) return n;
  stats_.bytes_in += static_cast<uint64_t>(n);
  if (role_ == LinkRole::kSimulator) peer_ = from;  // answer the board that talked last
  return n;
}

bool HilLink::send_bytes(const uint8_t* data, std::size_t size) {
  bool sent = false;
  if (pty_master_ >= 0) {
    sent = ::write(pty_master_, data, size) == static_cast<ssize_t>(size);
  } else if (serial_.is_open()) {
    sent = serial_.write(data, size);
  } else if (udp_.is_open() && peer_.port != 0) {
    sent = udp_.send(peer_, data, size);
  }
  if (sent) {
    ++stats_.frames_out;
    stats_.bytes_out += size;
  } else {
    ++stats_.send_failures;
  }
  return sent;
}

}  // namespace apflight::hitl
