// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One end of the HITL link: a serial device (termios, raw 8N1 at a baud rate), UDP
// ("udp:HOST:PORT") or, for the simulator, "pty": a new pseudo-terminal whose slave device
// (pty_slave()) the board opens as its serial port, a serial cable in a test. The simulator's end
// of a UDP link binds PORT and answers whoever talked to it last; the board's end sends to
// HOST:PORT from an ephemeral port. MAVLink frames in and out, parsed and checked (CRC_EXTRA) by
// the mavlink library. No threads: the owner polls; a frame the link cannot take whole is dropped
// and counted, never waited for.
#include <cstddef>
#include <cstdint>
#include <string>

#include "mavlink/frame.hpp"
#include "mavlink/parser.hpp"
#include "mavlink/serial_port.hpp"
#include "mavlink/udp_socket.hpp"

namespace apflight::hitl {

enum class LinkRole : uint8_t { kSimulator, kBoard };

struct LinkSpec {
  bool udp = false;
  bool pty = false;      // the simulator creates a pseudo-terminal pair
  std::string device;    // serial device path
  uint32_t address = 0;  // UDP: host byte order
  uint16_t port = 0;
};

// "udp:HOST:PORT" (HOST a dotted IPv4 address), "pty" or a device path. False with *error.
bool parse_link_spec(const std::string& text, LinkSpec* spec, std::string* error);

struct LinkStats {
  uint64_t frames_in = 0;
  uint64_t frames_out = 0;
  uint64_t bytes_in = 0;
  uint64_t bytes_out = 0;
  uint64_t send_failures = 0;  // frames the device or socket did not take
};

class HilLink {
 public:
  HilLink() = default;
  HilLink(const HilLink&) = delete;
  HilLink& operator=(const HilLink&) = delete;
  ~HilLink() { close(); }

  // Opens the link; baud is used by a serial device only. False with *error.
  bool open(const std::string& spec_text, LinkRole role, int32_t baud, std::string* error);
  void close();
  bool is_open() const { return serial_.is_open() || udp_.is_open() || pty_master_ >= 0; }
  int fd() const;
  bool is_udp() const { return spec_.udp; }
  // "pty": the device the board opens (e.g. /dev/pts/3).
  const std::string& pty_slave() const { return pty_slave_; }

  // Reads what is waiting (at most max_bytes) and calls on_frame(const Frame&) for each checked
  // frame. Returns the bytes read.
  template <class F>
  std::size_t poll(std::size_t max_bytes, F&& on_frame) {
    std::size_t total = 0;
    while (total < max_bytes) {
      const int n = read_chunk();
      if (n <= 0) break;
      total += static_cast<std::size_t>(n);
      for (int i = 0; i < n; ++i) {
        if (parser_.push(buf_[i])) {
          ++stats_.frames_in;
          on_frame(parser_.frame());
        }
      }
      if (spec_.udp) parser_.end_of_datagram();
    }
    return total;
  }

  template <class Message>
  bool send(const Message& m) {
    return send(m, sender_);
  }
  // As another sender on the same link (the simulator's scripted ground station beside it).
  template <class Message>
  bool send(const Message& m, mavlink::Sender& as) {
    uint8_t frame[mavlink::kMaxFrameBytes];
    const std::size_t n = mavlink::encode_message(m, as, nullptr, frame);
    return send_bytes(frame, n);
  }
  // A whole frame another module encoded (the board's MAVLink module).
  bool send_frame(const uint8_t* frame, std::size_t size) { return send_bytes(frame, size); }

  const LinkStats& stats() const { return stats_; }
  const mavlink::ParserStats& parser_stats() const { return parser_.stats(); }
  mavlink::Sender& sender() { return sender_; }

 private:
  int read_chunk();
  bool send_bytes(const uint8_t* data, std::size_t size);
  bool open_pty(std::string* error);

  LinkSpec spec_;
  LinkRole role_ = LinkRole::kBoard;
  mavlink::SerialPort serial_;
  mavlink::UdpSocket udp_;
  int pty_master_ = -1;
  std::string pty_slave_;
  mavlink::UdpEndpoint peer_{};  // UDP: where frames go (zero port: nobody heard yet)
  mavlink::Parser parser_;
  mavlink::Sender sender_;
  LinkStats stats_;
  uint8_t buf_[512]{};
};

}  // namespace apflight::hitl
