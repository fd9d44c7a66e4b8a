// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Static storage of one topic: a ring of sequence-locked slots per instance.
//
// One writer per instance, any number of readers, no lock: the slot's sequence word is
// 2*gen - 1 while message `gen` is being written and 2*gen once it is complete; a reader
// that wants generation g copies only when it reads exactly 2*g before and after the copy
// (a seqlock whose sequence also names the lap, so a reused slot is never mistaken). Readers never
// see a torn message and never block the writer. A topic whose instance has several publishers
// (`# SHARED_WRITERS` in its .msg: the planner, the DDS bridge and the simulator all write the
// trajectory) serialises its writers on a priority-inheriting mutex per instance, as uORB locks
// a write; a lower-priority writer holding it is boosted, and readers still take no lock. All
// memory is inside the object, which lives in static storage: nothing here ever allocates.
#include <pthread.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace apflight::bus {

// Something to wake when a topic instance is published (a work item, in practice).
class PublishListener {
 public:
  virtual void on_publish() = 0;

 protected:
  ~PublishListener() = default;
};

inline constexpr int kMaxListenersPerInstance = 8;

// Untyped view used by generic readers (logger, DDS bridge) and by the typed wrappers.
class TopicBufferBase {
 public:
  // Copies the message with 1-based generation `gen` of `instance` into dst (size_bytes()).
  // Returns false if that generation is not (or no longer) in the ring.
  bool copy_generation(int instance, uint64_t gen, void* dst) const;
  // Copies the newest message; returns its generation (0: nothing published yet).
  uint64_t copy_latest(int instance, void* dst) const;
  uint64_t generation(int instance) const {
    return valid_instance(instance) ? inst(instance).generation.load(std::memory_order_acquire) : 0;
  }
  // Publishes a message (the caller owns the instance, or the topic has shared writers).
  void publish(int instance, const void* src);
  bool shared_writers() const { return shared_writers_; }
  // Claims the next free instance for a new publisher; -1 when all are taken.
  int advertise();
  // Instances with a publisher so far.
  int advertised_count() const { return advertised_.load(std::memory_order_acquire); }
  bool add_listener(int instance, PublishListener* l);
  void remove_listener(int instance, PublishListener* l);

  std::size_t size_bytes() const { return size_; }
  int queue_length() const { return queue_length_; }
  int max_instances() const { return max_instances_; }
  bool valid_instance(int i) const { return i >= 0 && i < max_instances_; }

 protected:
  struct InstanceHeader {
    std::atomic<uint64_t> generation{0};  // messages published so far
    std::atomic<PublishListener*> listeners[kMaxListenersPerInstance]{};
    pthread_mutex_t writer_lock;  // shared-writer topics only (initialised then)
  };
  struct SlotHeader {
    std::atomic<uint64_t> seq{0};  // 2*gen - 1 while writing gen, 2*gen when complete
  };

  constexpr TopicBufferBase(std::byte* storage, std::size_t size, std::size_t slot_stride,
                            std::size_t instance_stride, int queue_length, int max_instances,
                            bool shared_writers)
      : storage_(storage),
        size_(size),
        slot_stride_(slot_stride),
        instance_stride_(instance_stride),
        queue_length_(queue_length),
        max_instances_(max_instances),
        shared_writers_(shared_writers) {}
  // The writer lock of a shared-writer instance: priority inheritance, so a high-priority
  // writer waits at most for one copy of the message by a lower-priority one.
  // A PI mutex holds no resource while unlocked (a futex word), so it is never destroyed: the
  // buffers live until exit, when another thread may still publish.
  static void init_writer_lock(InstanceHeader& h);

 private:
  InstanceHeader& inst(int i) const {
    return *reinterpret_cast<InstanceHeader*>(storage_ +
                                              static_cast<std::size_t>(i) * instance_stride_);
  }
  SlotHeader& slot(int i, uint64_t gen) const {
    const std::size_t index =
        static_cast<std::size_t>((gen - 1) % static_cast<uint64_t>(queue_length_));
    return *reinterpret_cast<SlotHeader*>(storage_ +
                                          static_cast<std::size_t>(i) * instance_stride_ +
                                          kInstanceHeaderBytes + index * slot_stride_);
  }
  static std::byte* payload(SlotHeader& s) {
    return reinterpret_cast<std::byte*>(&s) + kSlotHeaderBytes;
  }

 public:
  static constexpr std::size_t kCacheLine = 64;
  static constexpr std::size_t kInstanceHeaderBytes =
      (sizeof(InstanceHeader) + kCacheLine - 1) / kCacheLine * kCacheLine;
  static constexpr std::size_t kSlotHeaderBytes = 8;  // keeps 8-byte payload alignment

 private:
  std::byte* storage_;
  std::size_t size_;
  std::size_t slot_stride_;
  std::size_t instance_stride_;
  int queue_length_;
  int max_instances_;
  bool shared_writers_;
  std::atomic<int> advertised_{0};
};

template <class T, int QueueLength, int MaxInstances, bool SharedWriters = false>
class TopicBuffer final : public TopicBufferBase {
  static_assert(QueueLength >= 1 && MaxInstances >= 1);
  static constexpr std::size_t kSlotStride =
      (kSlotHeaderBytes + sizeof(T) + kCacheLine - 1) / kCacheLine * kCacheLine;
  static constexpr std::size_t kInstanceStride = kInstanceHeaderBytes + kSlotStride * QueueLength;

 public:
  TopicBuffer()
      : TopicBufferBase(storage_, sizeof(T), kSlotStride, kInstanceStride, QueueLength,
                        MaxInstances, SharedWriters) {
    // Headers are trivially zero-initialised atomics in zeroed static storage; construct them
    // explicitly so the object is also valid outside static storage (tests).
    for (int i = 0; i < MaxInstances; ++i) {
      std::byte* base = storage_ + static_cast<std::size_t>(i) * kInstanceStride;
      auto* header = new (base) InstanceHeader();
      if (SharedWriters) init_writer_lock(*header);
      for (int k = 0; k < QueueLength; ++k)
        new (base + kInstanceHeaderBytes + k * kSlotStride) SlotHeader();
    }
  }
  TopicBuffer(const TopicBuffer&) = delete;
  TopicBuffer& operator=(const TopicBuffer&) = delete;

 private:
  alignas(kCacheLine) std::byte storage_[kInstanceStride * MaxInstances]{};
};

}  // namespace apflight::bus
