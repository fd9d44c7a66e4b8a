// SPDX-License-Identifier: BSD-3-Clause
#include "work_queue/work_queue.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <new>

namespace apflight::wq {

namespace {
constexpr uint64_t kNever = std::numeric_limits<uint64_t>::max();
}

// ---------------------------------------------------------------- WorkItem

WorkItem::WorkItem(const char* name, QueueId queue) : name_(name), queue_(queue) {
  WorkQueueManager::instance().queue(queue_).attach(this);
}

WorkItem::~WorkItem() {
  for (int i = 0; i < kMaxCallbackTopics; ++i) {
    if (cb_topics_[i] != nullptr) cb_topics_[i]->remove_listener(cb_instances_[i], this);
  }
  WorkQueue& q = WorkQueueManager::instance().queue(queue_);
  q.remove(this);
  q.detach(this);
}

void WorkItem::ScheduleNow() {
  if (pending_.exchange(true, std::memory_order_acq_rel)) {
    ++stats_.coalesced;
    return;
  }
  WorkQueueManager::instance().queue(queue_).schedule(this);
}

bool WorkItem::ScheduleOnInterval(uint64_t interval_us, uint64_t delay_us) {
  if (interval_us == 0) return false;
  interval_us_ = interval_us;
  timer_period_us_ = interval_us;
  const uint64_t now = time::now_us();
  return WorkQueueManager::instance().queue(queue_).add_timer(
      this, now + (delay_us ? delay_us : interval_us));
}

void WorkItem::ScheduleClear() {
  interval_us_ = 0;
  WorkQueueManager::instance().queue(queue_).remove(this);
}

bool WorkItem::ScheduleOnPublish(bus::TopicBufferBase& topic, int instance) {
  for (int i = 0; i < kMaxCallbackTopics; ++i) {
    if (cb_topics_[i] == nullptr) {
      if (!topic.add_listener(instance, this)) return false;
      cb_topics_[i] = &topic;
      cb_instances_[i] = instance;
      return true;
    }
  }
  return false;
}

// ---------------------------------------------------------------- WorkQueue

bool WorkQueue::attach(WorkItem* item) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (item_count_ >= kMaxItems) return false;
  items_[item_count_++] = item;
  return true;
}

void WorkQueue::detach(WorkItem* item) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (int i = 0; i < item_count_; ++i) {
    if (items_[i] == item) {
      items_[i] = items_[--item_count_];
      items_[item_count_] = nullptr;
      return;
    }
  }
}

void WorkQueue::schedule(WorkItem* item) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    item->ready_since_us_ = time::now_us();
    item->next_ = nullptr;
    if (tail_) {
      tail_->next_ = item;
    } else {
      head_ = item;
    }
    tail_ = item;
  }
  cv_.notify_one();
}

bool WorkQueue::add_timer(WorkItem* item, uint64_t first_due_us) {
  bool ok = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    item->next_due_us_ = first_due_us;
    for (auto& t : timers_) {
      if (t == item) {
        ok = true;
        break;
      }
    }
    for (auto& t : timers_) {
      if (ok) break;
      if (t == nullptr) {
        t = item;
        ok = true;
      }
    }
  }
  cv_.notify_one();
  return ok;
}

void WorkQueue::remove(WorkItem* item) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& t : timers_) {
    if (t == item) t = nullptr;
  }
  WorkItem* prev = nullptr;
  for (WorkItem* it = head_; it != nullptr; it = it->next_) {
    if (it == item) {
      (prev ? prev->next_ : head_) = it->next_;
      if (tail_ == it) tail_ = prev;
      it->pending_.store(false, std::memory_order_release);
      break;
    }
    prev = it;
  }
}

uint64_t WorkQueue::next_due_locked() const {
  uint64_t due = kNever;
  for (const WorkItem* t : timers_) {
    if (t != nullptr) due = std::min(due, t->next_due_us_);
  }
  return due;
}

uint64_t WorkQueue::next_due_us() {
  std::lock_guard<std::mutex> lock(mutex_);
  return next_due_locked();
}

void WorkQueue::fire_due_timers_locked(uint64_t now_us) {
  for (WorkItem* t : timers_) {
    if (t == nullptr || t->next_due_us_ > now_us) continue;
    const uint64_t due = t->next_due_us_;
    t->next_due_us_ += t->interval_us_;
    if (t->next_due_us_ <= now_us) {
      // Late by one or more whole periods: skip them, count them, realign to the grid.
      const uint64_t missed = (now_us - t->next_due_us_) / t->interval_us_ + 1;
      t->stats_.add_deadline_misses(missed);
      t->next_due_us_ += missed * t->interval_us_;
    }
    if (t->pending_.exchange(true, std::memory_order_acq_rel)) {
      t->stats_.add_deadline_misses(1);  // previous period has not even started
      continue;
    }
    t->ready_since_us_ = due;
    t->next_ = nullptr;
    if (tail_) {
      tail_->next_ = t;
    } else {
      head_ = t;
    }
    tail_ = t;
  }
}

void WorkQueue::fire_due_timers(uint64_t now_us) {
  std::lock_guard<std::mutex> lock(mutex_);
  fire_due_timers_locked(now_us);
}

WorkItem* WorkQueue::pop_locked() {
  WorkItem* it = head_;
  if (it == nullptr) return nullptr;
  head_ = it->next_;
  if (head_ == nullptr) tail_ = nullptr;
  it->next_ = nullptr;
  return it;
}

void WorkQueue::run_item(WorkItem* it, uint64_t ready_since_us) {
  const uint64_t start_us = time::now_us();
  const uint64_t t0 = time::wall_ns();
  it->Run();
  const uint64_t t1 = time::wall_ns();
  it->stats_.record_run(start_us, start_us > ready_since_us ? start_us - ready_since_us : 0,
                        t1 - t0, it->nominal_interval_us());
  // An item run on publish misses its deadline when it finishes more than one nominal period
  // after its input arrived (the next input is due). Measured on the stack's clock, so a
  // lockstep run, where time stands still during Run, only misses if scheduled late.
  if (it->interval_us_ == 0 && it->nominal_interval_us_ > 0 &&
      time::now_us() - ready_since_us > it->nominal_interval_us_) {
    it->stats_.add_deadline_misses(1);
  }
}

bool WorkQueue::run_one() {
  WorkItem* it = nullptr;
  uint64_t ready = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    it = pop_locked();
    if (it == nullptr) return false;
    ready = it->ready_since_us_;
    // Cleared before Run so a publish during Run schedules the item again.
    it->pending_.store(false, std::memory_order_release);
  }
  run_item(it, ready);
  return true;
}

WorkQueue::ThreadStart WorkQueue::start_thread(bool realtime, int cpu) {
  running_.store(true);
  thread_ = std::thread([this] { thread_main(); });
  pthread_setname_np(thread_.native_handle(), cfg_.name);
  ThreadStart r{true, true};
  if (realtime) {
    sched_param sp{};
    sp.sched_priority = cfg_.rt_priority;
    r.sched_fifo_ok = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp) == 0;
  }
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    r.pin_ok = cpu < CPU_SETSIZE;
    if (r.pin_ok) {
      CPU_SET(cpu, &set);
      r.pin_ok = pthread_setaffinity_np(thread_.native_handle(), sizeof(set), &set) == 0;
    }
    if (!r.pin_ok) {
      std::fprintf(stderr, "work_queue: warning: cannot pin %s to CPU %d; it runs on any CPU\n",
                   cfg_.name, cpu);
    }
  }
  return r;
}

void WorkQueue::stop_thread() {
  if (!thread_.joinable()) return;
  running_.store(false);
  cv_.notify_all();
  thread_.join();
}

void WorkQueue::thread_main() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (running_.load()) {
    fire_due_timers_locked(time::now_us());
    if (WorkItem* it = pop_locked()) {
      const uint64_t ready = it->ready_since_us_;
      it->pending_.store(false, std::memory_order_release);
      lock.unlock();
      run_item(it, ready);
      lock.lock();
      continue;
    }
    const uint64_t due = next_due_locked();
    if (due == kNever) {
      cv_.wait(lock);
    } else {
      const uint64_t now = time::now_us();
      if (due > now) cv_.wait_for(lock, std::chrono::microseconds(due - now));
    }
  }
}

// ---------------------------------------------------------------- WorkQueueManager

WorkQueueManager::WorkQueueManager() {
  // Static storage for the queues: placement into a static buffer keeps them off the heap.
  alignas(WorkQueue) static std::byte storage[kQueueCount][sizeof(WorkQueue)];
  for (int i = 0; i < kQueueCount; ++i) queues_[i] = new (storage[i]) WorkQueue(kQueueConfigs[i]);
}

WorkQueueManager& WorkQueueManager::instance() {
  static WorkQueueManager m;
  return m;
}

void WorkQueueManager::run_ready() {
  for (;;) {
    bool ran = false;
    for (WorkQueue* q : queues_) {  // highest priority first; restart after every item
      if (q->run_one()) {
        ran = true;
        break;
      }
    }
    if (!ran) return;
  }
}

void WorkQueueManager::advance_to(time::Micros t_us) {
  for (;;) {
    run_ready();
    uint64_t due = kNever;
    for (WorkQueue* q : queues_) due = std::min(due, q->next_due_us());
    if (due > t_us) break;
    time::set_lockstep_time(due);
    const uint64_t now = time::now_us();
    for (WorkQueue* q : queues_) q->fire_due_timers(now);
  }
  time::set_lockstep_time(t_us);
  run_ready();
}

StartResult WorkQueueManager::start_threads(const ThreadOptions& opt) {
  StartResult r;
  if (opt.realtime && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    r.mlock_failed = true;
    std::fprintf(stderr,
                 "work_queue: warning: mlockall failed (needs CAP_IPC_LOCK or a higher "
                 "RLIMIT_MEMLOCK); pages may be swapped out\n");
  }
  for (int i = 0; i < kQueueCount; ++i) {
    const WorkQueue::ThreadStart t = queues_[i]->start_thread(opt.realtime, opt.cpu[i]);
    r.sched_fifo_refused += t.sched_fifo_ok ? 0 : 1;
    r.pin_failed += t.pin_ok ? 0 : 1;
  }
  if (r.sched_fifo_refused > 0) {
    std::fprintf(stderr,
                 "work_queue: warning: SCHED_FIFO refused for %d of %d queues (needs root, "
                 "CAP_SYS_NICE or RLIMIT_RTPRIO >= %d); running at normal priority: expect "
                 "jitter and deadline misses under load\n",
                 r.sched_fifo_refused, kQueueCount, kQueueConfigs[0].rt_priority);
  }
  threads_running_ = true;
  return r;
}

void WorkQueueManager::stop_threads() {
  for (WorkQueue* q : queues_) q->stop_thread();
  threads_running_ = false;
}

int WorkQueueManager::collect_status(StatusRow* rows, int max_rows) const {
  int n = 0;
  for (const WorkQueue* q : queues_) {
    for (int i = 0; i < q->item_count() && n < max_rows; ++i) {
      const WorkItem* it = q->item(i);
      const RunStats& s = it->stats();
      const uint64_t nominal = it->nominal_interval_us();
      rows[n++] = StatusRow{q->name(),
                            it->name(),
                            nominal ? 1e6 / static_cast<double>(nominal) : 0.0,
                            s.measured_rate_hz(),
                            s.runs.load(std::memory_order_relaxed),
                            s.mean_run_us(),
                            s.max_run_us(),
                            s.latency_quantile_us(0.99),
                            nominal ? s.jitter_quantile_us(0.99) : 0.0,
                            static_cast<double>(s.jitter.max_us()),
                            s.deadline_misses.load(std::memory_order_relaxed),
                            s.coalesced.load(std::memory_order_relaxed)};
    }
  }
  return n;
}

int WorkQueueManager::format_status(char* buf, int size) const {
  if (size <= 0) return 0;
  constexpr int kMaxRows = kQueueCount * WorkQueue::kMaxItems;
  StatusRow rows[kMaxRows];
  const int count = collect_status(rows, kMaxRows);
  auto room = [&](int used) { return static_cast<std::size_t>(used < size ? size - used : 0); };
  int n = std::snprintf(buf, room(0), "%-11s %-18s %8s %10s %9s %9s %10s %10s %10s %7s %7s\n",
                        "queue", "item", "rate_hz", "runs", "mean_us", "max_us", "p99lat_us",
                        "p99jit_us", "maxjit_us", "misses", "coalesc");
  for (int i = 0; i < count && n < size; ++i) {
    const StatusRow& r = rows[i];
    n += std::snprintf(buf + n, room(n),
                       "%-11s %-18s %8.1f %10llu %9.2f %9.2f %10.0f %10.0f %10.0f %7llu %7llu\n",
                       r.queue, r.item, r.measured_rate_hz, static_cast<unsigned long long>(r.runs),
                       r.run_mean_us, r.run_max_us, r.latency_p99_us, r.jitter_p99_us,
                       r.jitter_max_us, static_cast<unsigned long long>(r.deadline_misses),
                       static_cast<unsigned long long>(r.coalesced));
  }
  return n < size ? n : size - 1;
}

}  // namespace apflight::wq
