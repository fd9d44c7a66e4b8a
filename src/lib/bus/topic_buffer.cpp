// SPDX-License-Identifier: BSD-3-Clause
#include "bus/topic_buffer.hpp"

namespace apflight::bus {

namespace {
// A reader retries while the writer is mid-copy; the writer copies at most a few kB, so a
// handful of retries suffices. The bound keeps a reader from spinning forever if a writer
// thread is descheduled mid-write: it then reports "no data" for this call.
constexpr int kMaxReadRetries = 1 << 16;
}  // namespace

void TopicBufferBase::init_writer_lock(InstanceHeader& h) {
  pthread_mutexattr_t a;
  pthread_mutexattr_init(&a);
  pthread_mutexattr_setprotocol(&a, PTHREAD_PRIO_INHERIT);
  pthread_mutex_init(&h.writer_lock, &a);
  pthread_mutexattr_destroy(&a);
}

void TopicBufferBase::publish(int instance, const void* src) {
  if (!valid_instance(instance)) return;
  InstanceHeader& ih = inst(instance);
  if (shared_writers_) pthread_mutex_lock(&ih.writer_lock);
  const uint64_t gen = ih.generation.load(std::memory_order_relaxed) + 1;
  SlotHeader& s = slot(instance, gen);
  s.seq.store(2 * gen - 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  std::memcpy(payload(s), src, size_);
  s.seq.store(2 * gen, std::memory_order_release);
  ih.generation.store(gen, std::memory_order_release);
  if (shared_writers_) pthread_mutex_unlock(&ih.writer_lock);
  for (auto& l : ih.listeners) {
    PublishListener* p = l.load(std::memory_order_acquire);
    if (p != nullptr) p->on_publish();
  }
}

bool TopicBufferBase::copy_generation(int instance, uint64_t gen, void* dst) const {
  if (!valid_instance(instance) || gen == 0) return false;
  SlotHeader& s = slot(instance, gen);
  for (int attempt = 0; attempt < kMaxReadRetries; ++attempt) {
    const uint64_t s1 = s.seq.load(std::memory_order_acquire);
    if (s1 == 2 * gen - 1) continue;  // being written right now
    if (s1 != 2 * gen) return false;  // not published yet, or already overwritten
    std::memcpy(dst, payload(s), size_);
    std::atomic_thread_fence(std::memory_order_acquire);
    return s.seq.load(std::memory_order_relaxed) == s1;
  }
  return false;
}

uint64_t TopicBufferBase::copy_latest(int instance, void* dst) const {
  for (int attempt = 0; attempt < kMaxReadRetries; ++attempt) {
    const uint64_t gen = generation(instance);
    if (gen == 0) return 0;
    if (copy_generation(instance, gen, dst)) return gen;
  }
  return 0;
}

int TopicBufferBase::advertise() {
  int n = advertised_.load(std::memory_order_relaxed);
  while (n < max_instances_) {
    if (advertised_.compare_exchange_weak(n, n + 1, std::memory_order_acq_rel)) return n;
  }
  return -1;
}

bool TopicBufferBase::add_listener(int instance, PublishListener* l) {
  if (!valid_instance(instance) || l == nullptr) return false;
  for (auto& slot_ptr : inst(instance).listeners) {
    PublishListener* expected = nullptr;
    if (slot_ptr.compare_exchange_strong(expected, l, std::memory_order_acq_rel)) return true;
    if (expected == l) return true;
  }
  return false;
}

void TopicBufferBase::remove_listener(int instance, PublishListener* l) {
  if (!valid_instance(instance)) return;
  for (auto& slot_ptr : inst(instance).listeners) {
    PublishListener* expected = l;
    slot_ptr.compare_exchange_strong(expected, nullptr, std::memory_order_acq_rel);
  }
}

}  // namespace apflight::bus
