// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A non-blocking IPv4 UDP socket and the table of ground stations heard on it. No threads: the
// owner polls.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace apflight::mavlink {

struct UdpEndpoint {
  uint32_t address = 0;  // host byte order
  uint16_t port = 0;
  bool operator==(const UdpEndpoint& o) const { return address == o.address && port == o.port; }
  static UdpEndpoint from_bytes(uint8_t a, uint8_t b, uint8_t c, uint8_t d, uint16_t port) {
    return {(static_cast<uint32_t>(a) << 24) | (static_cast<uint32_t>(b) << 16) |
                (static_cast<uint32_t>(c) << 8) | d,
            port};
  }
};

class UdpSocket {
 public:
  UdpSocket() = default;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket() { close(); }

  // Binds local_port on every interface. False with *error on failure.
  bool open(uint16_t local_port, std::string* error);
  void close();
  bool is_open() const { return fd_ >= 0; }
  // One datagram into buf, its size (0 .. capacity), or -1 when none is waiting.
  int receive(uint8_t* buf, std::size_t capacity, UdpEndpoint* from);
  // False when the datagram could not be sent (counted by the caller).
  bool send(const UdpEndpoint& to, const uint8_t* data, std::size_t size);
  int fd() const { return fd_; }  // for wait_readable()

 private:
  int fd_ = -1;
};

// The ground stations that talked to the vehicle recently, plus the configured default one,
// which always receives (it is where QGroundControl listens before it has heard the vehicle).
class PeerTable {
 public:
  static constexpr int kMaxPeers = 4;
  static constexpr uint64_t kForgetAfterUs = 10'000'000;

  explicit PeerTable(UdpEndpoint default_peer) : default_(default_peer) {}
  // A datagram from this endpoint; returns its index. When the table is full the peer heard
  // least recently makes room.
  int heard(const UdpEndpoint& from, uint64_t now_us);
  // Calls f(endpoint) for the default peer and every peer heard within kForgetAfterUs.
  template <class F>
  void for_each(uint64_t now_us, F&& f) const {
    f(default_);
    for (const Peer& p : peers_) {
      if (p.used && now_us - p.last_heard_us <= kForgetAfterUs && !(p.endpoint == default_)) {
        f(p.endpoint);
      }
    }
  }
  const UdpEndpoint& endpoint(int index) const { return peers_[index].endpoint; }
  int active_count(uint64_t now_us) const;

 private:
  struct Peer {
    UdpEndpoint endpoint;
    uint64_t last_heard_us = 0;
    bool used = false;
  };
  UdpEndpoint default_;
  std::array<Peer, kMaxPeers> peers_{};
};

}  // namespace apflight::mavlink
