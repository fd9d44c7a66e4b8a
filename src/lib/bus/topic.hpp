// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Typed publish/subscribe on the static topic storage (uORB-like).
//
//   bus::Publication<msg::VehicleState> pub;            // claims an instance on first publish
//   pub.publish(state);
//   bus::Subscription<msg::VehicleState> sub;           // instance 0
//   if (sub.update(&state)) { ... }                     // newest (queue length 1) or next in order
//
// Storage for every topic is a function-local static TopicBuffer sized at compile time from
// the generated topic traits: no heap, ever.
#include <cstdint>
#include <type_traits>

#include "apflight/msg/topic_id.hpp"
#include "bus/topic_buffer.hpp"

namespace apflight::bus {

template <class T>
using BufferFor =
    TopicBuffer<T, msg::TopicTraits<T>::kQueueLength, msg::TopicTraits<T>::kMaxInstances,
                msg::TopicTraits<T>::kSharedWriters>;

template <class T>
BufferFor<T>& topic_storage() {
  static BufferFor<T> buffer;
  return buffer;
}

template <class T>
class Publication {
  static_assert(std::is_trivially_copyable_v<T>, "messages are plain structs");

 public:
  // instance < 0: claim the next free instance when first published (multi-instance topics).
  explicit Publication(int instance = -1) : instance_(instance) {}

  // Returns false only if no instance could be claimed (all taken).
  bool publish(const T& m) {
    if (instance_ < 0) {
      instance_ = topic_storage<T>().advertise();
      if (instance_ < 0) {
        ++failed_;
        return false;
      }
    }
    topic_storage<T>().publish(instance_, &m);
    return true;
  }
  int instance() const { return instance_; }
  uint32_t failed_count() const { return failed_; }

 private:
  int instance_;
  uint32_t failed_ = 0;
};

// Untyped subscription on one topic instance (generic readers: the DDS bridge). Not
// thread-safe itself: one reader thread per subscription object.
class RawSubscription {
 public:
  RawSubscription(TopicBufferBase& buffer, int instance) : buf_(&buffer), instance_(instance) {}

  bool updated() const { return buf_->generation(instance_) != last_gen_; }

  // Copies the newest message (even if already seen); false if nothing was ever published.
  bool copy(void* out) {
    const uint64_t gen = buf_->copy_latest(instance_, out);
    if (gen == 0) return false;
    last_gen_ = gen;
    return true;
  }

  // Copies the next unseen message: in publication order for queued topics (counting any
  // lost to overflow), the newest for queue length 1. False when there is nothing new.
  bool update(void* out) {
    const uint64_t newest = buf_->generation(instance_);
    if (newest == last_gen_) return false;
    uint64_t next = last_gen_ + 1;
    const uint64_t q = static_cast<uint64_t>(buf_->queue_length());
    if (newest - last_gen_ > q) {
      lost_ += static_cast<uint32_t>(newest - last_gen_ - q);
      next = newest - q + 1;
    }
    for (; next <= newest; ++next) {
      if (buf_->copy_generation(instance_, next, out)) {
        last_gen_ = next;
        return true;
      }
      ++lost_;  // overwritten while we looked
    }
    // Fell behind a fast writer entirely: take the newest.
    return copy(out);
  }

  int instance() const { return instance_; }
  uint64_t last_generation() const { return last_gen_; }
  uint32_t lost_count() const { return lost_; }
  bool advertised() const { return buf_->advertised_count() > instance_; }

 private:
  TopicBufferBase* buf_;
  int instance_;
  uint64_t last_gen_ = 0;
  uint32_t lost_ = 0;
};

template <class T>
class Subscription {
  static_assert(std::is_trivially_copyable_v<T>, "messages are plain structs");

 public:
  explicit Subscription(int instance = 0) : raw_(topic_storage<T>(), instance) {}

  bool updated() const { return raw_.updated(); }
  // Copies the newest message (even if already seen); false if nothing was ever published.
  bool copy(T* out) { return raw_.copy(out); }
  // Copies the next unseen message (see RawSubscription::update).
  bool update(T* out) { return raw_.update(out); }

  int instance() const { return raw_.instance(); }
  uint64_t last_generation() const { return raw_.last_generation(); }
  uint32_t lost_count() const { return raw_.lost_count(); }
  bool advertised() const { return raw_.advertised(); }

 private:
  RawSubscription raw_;
};

}  // namespace apflight::bus
