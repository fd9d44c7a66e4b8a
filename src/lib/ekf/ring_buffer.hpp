// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Fixed-capacity FIFO ring buffer (no heap). Used for the IMU samples between the fusion
// horizon and "now", and for sensor samples waiting for the horizon to reach their time.
#include <array>
#include <cstddef>

namespace apflight::ekf {

template <typename T, std::size_t Capacity>
class RingBuffer {
  static_assert(Capacity > 0, "RingBuffer needs a positive capacity");

 public:
  static constexpr std::size_t capacity() { return Capacity; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == Capacity; }
  void clear() { head_ = size_ = 0; }

  // Appends; when full the oldest element is overwritten. Returns false in that case.
  bool push_back(const T& item) {
    bool dropped = false;
    if (full()) {
      pop_front();
      dropped = true;
    }
    data_[(head_ + size_) % Capacity] = item;
    ++size_;
    return !dropped;
  }
  // Preconditions (not checked in release builds): !empty().
  const T& front() const { return data_[head_]; }
  const T& back() const { return data_[(head_ + size_ - 1) % Capacity]; }
  void pop_front() {
    if (size_ == 0) return;
    head_ = (head_ + 1) % Capacity;
    --size_;
  }
  // i = 0 is the oldest element.
  const T& operator[](std::size_t i) const { return data_[(head_ + i) % Capacity]; }

 private:
  std::array<T, Capacity> data_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace apflight::ekf
