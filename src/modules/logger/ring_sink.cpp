// SPDX-License-Identifier: BSD-3-Clause
#include "logger/ring_sink.hpp"

#include <algorithm>
#include <cstring>

namespace apflight::logger {

RingSink::RingSink(std::FILE* file, std::size_t capacity_bytes)
    : file_(file), buf_(new uint8_t[capacity_bytes]), cap_(capacity_bytes) {
  thread_ = std::thread([this] { writer_main(); });
}

RingSink::~RingSink() {
  flush_and_stop();
}

bool RingSink::write_parts(const void* const* parts, const std::size_t* sizes, int n) {
  std::size_t total = 0;
  for (int i = 0; i < n; ++i) total += sizes[i];
  {
    std::lock_guard<std::mutex> lock(m_);
    if (stop_ || cap_ - used_ < total) {
      ++dropped_;
      return false;
    }
    for (int i = 0; i < n; ++i) {
      const auto* p = static_cast<const uint8_t*>(parts[i]);
      std::size_t left = sizes[i];
      while (left > 0) {
        const std::size_t chunk = std::min(left, cap_ - head_);
        std::memcpy(buf_.get() + head_, p, chunk);
        head_ = (head_ + chunk) % cap_;
        p += chunk;
        left -= chunk;
      }
    }
    used_ += total;
  }
  cv_.notify_one();
  return true;
}

void RingSink::writer_main() {
  std::unique_lock<std::mutex> lock(m_);
  for (;;) {
    cv_.wait(lock, [&] { return used_ > 0 || stop_; });
    if (used_ == 0 && stop_) break;
    // Write the contiguous part outside the lock; the producer only appends.
    const std::size_t chunk = std::min(used_, cap_ - tail_);
    const uint8_t* p = buf_.get() + tail_;
    lock.unlock();
    std::fwrite(p, 1, chunk, file_);
    lock.lock();
    tail_ = (tail_ + chunk) % cap_;
    used_ -= chunk;
  }
  std::fflush(file_);
}

void RingSink::flush_and_stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
  }
  cv_.notify_one();
  thread_.join();
}

}  // namespace apflight::logger
