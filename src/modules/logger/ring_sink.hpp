// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// ULog sink for real-time mode: a fixed ring buffer filled by the logger work item and
// drained to the file by a writer thread, so file I/O never blocks a work queue. When the
// ring is full, whole messages are dropped and counted (the logger then writes a dropout).
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

#include "ulog/ulog_writer.hpp"

namespace apflight::logger {

class RingSink final : public ulog::Sink {
 public:
  // capacity_bytes is allocated here, once, at start-up.
  RingSink(std::FILE* file, std::size_t capacity_bytes);
  ~RingSink();
  bool write_parts(const void* const* parts, const std::size_t* sizes, int n) override;
  void flush_and_stop();
  uint64_t dropped() const { return dropped_; }

 private:
  void writer_main();
  std::FILE* file_;
  std::unique_ptr<uint8_t[]> buf_;
  std::size_t cap_;
  std::size_t head_ = 0;  // next write position (producer)
  std::size_t tail_ = 0;  // next read position (writer thread)
  std::size_t used_ = 0;
  uint64_t dropped_ = 0;
  bool stop_ = false;
  std::mutex m_;
  std::condition_variable cv_;
  std::thread thread_;
};

// Lockstep (SITL) sink: synchronous buffered writes, so the log is byte-identical run to run.
class FileSink final : public ulog::Sink {
 public:
  explicit FileSink(std::FILE* file) : file_(file) {}
  bool write_parts(const void* const* parts, const std::size_t* sizes, int n) override {
    for (int i = 0; i < n; ++i) {
      if (std::fwrite(parts[i], 1, sizes[i], file_) != sizes[i]) return false;
    }
    return true;
  }

 private:
  std::FILE* file_;
};

}  // namespace apflight::logger
