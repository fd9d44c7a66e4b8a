// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace apflight::mavlink {

namespace {

sockaddr_in to_sockaddr(const UdpEndpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(e.address);
  a.sin_port = htons(e.port);
  return a;
}

}  // namespace

bool UdpSocket::open(uint16_t local_port, std::string* error) {
  close();
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    if (error) *error = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  sockaddr_in a = to_sockaddr({INADDR_ANY, local_port});
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
    if (error) {
      *error = "bind UDP port " + std::to_string(local_port) + ": " + std::strerror(errno);
    }
    close();
    return false;
  }
  return true;
}

void UdpSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

int UdpSocket::receive(uint8_t* buf, std::size_t capacity, UdpEndpoint* from) {
  if (fd_ < 0) return -1;
  sockaddr_in a{};
  socklen_t len = sizeof(a);
  const ssize_t n = ::recvfrom(fd_, buf, capacity, 0, reinterpret_cast<sockaddr*>(&a), &len);
  if (n < 0) return -1;
  from->address = ntohl(a.sin_addr.s_addr);
  from->port = ntohs(a.sin_port);
  return static_cast<int>(n);
}

bool UdpSocket::send(const UdpEndpoint& to, const uint8_t* data, std::size_t size) {
  if (fd_ < 0) return false;
  const sockaddr_in a = to_sockaddr(to);
  return ::sendto(fd_, data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&a),
                  sizeof(a)) == static_cast<ssize_t>(size);
}

int PeerTable::heard(const UdpEndpoint& from, uint64_t now_us) {
  int oldest = 0;
  for (int i = 0; i < kMaxPeers; ++i) {
    Peer& p = peers_[i];
    if (p.used && p.endpoint == from) {
      p.last_heard_us = now_us;
      return i;
    }
    if (!p.used || p.last_heard_us < peers_[oldest].last_heard_us) oldest = i;
    if (!p.used) break;
  }
  peers_[oldest] = Peer{from, now_us, true};
  return oldest;
}

int PeerTable::active_count(uint64_t now_us) const {
  int n = 0;
  for (const Peer& p : peers_) n += p.used && now_us - p.last_heard_us <= kForgetAfterUs;
  return n;
}

}  // namespace apflight::mavlink
