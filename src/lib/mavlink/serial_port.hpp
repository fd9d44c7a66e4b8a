// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A serial device (telemetry radio, USB-serial adapter) in raw 8N1 mode, non-blocking. No
// threads: the owner polls. A write the device cannot take whole is dropped, never waited for:
// a radio's buffer full means the link is over budget, and waiting would stall the link.
#include <cstddef>
#include <cstdint>
#include <string>

namespace apflight::mavlink {

class SerialPort {
 public:
  SerialPort() = default;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort() { close(); }

  // The baud rates open() accepts (the termios standard rates radios use).
  static bool supported_baud(int32_t baud);
  // Opens the device raw 8N1 at baud. False with *error (the device and why) on failure.
  bool open(const std::string& device, int32_t baud, std::string* error);
  void close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  // Bytes waiting, up to capacity, or -1 when none are.
  int read(uint8_t* buf, std::size_t capacity);
  // True when the device took all size bytes; false (nothing or part sent) otherwise.
  bool write(const uint8_t* data, std::size_t size);

 private:
  int fd_ = -1;
};

}  // namespace apflight::mavlink
