// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Fixed-rate work queues (PX4's WorkQueue/ScheduledWorkItem, without the heap).
//
// A work queue is a named context with a priority. Items on one queue run to completion, one
// at a time, in the order they became ready. Two execution modes:
//  - threaded: one thread per queue (SCHED_FIFO at the queue's priority when permitted);
//  - lockstep: no threads; the simulator calls WorkQueueManager::advance_to(t), which jumps
//    the lockstep clock to each due time in turn and runs every ready item, highest-priority
//    queue first, before time moves on. Same inputs => same order => deterministic runs.
// All storage is fixed: intrusive lists and fixed timer tables.
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "bus/topic_buffer.hpp"
#include "time/clock.hpp"
#include "work_queue/run_stats.hpp"

namespace apflight::wq {

enum class QueueId : uint8_t { kRateCtrl, kEstimator, kMpc, kLpDefault, kLogger, kPlanner, kCount };
inline constexpr int kQueueCount = static_cast<int>(QueueId::kCount);

struct QueueConfig {
  const char* name;
  int rt_priority;  // SCHED_FIFO priority in threaded real-time mode (higher runs first)
};
// PX4-like order: the inner loop first, logging last; the onboard planner's optimisations
// (tens of ms) run below everything, logging included.
inline constexpr QueueConfig kQueueConfigs[kQueueCount] = {{"rate_ctrl", 90}, {"estimator", 80},
                                                           {"mpc", 70},       {"lp_default", 30},
                                                           {"logger", 10},    {"lp_planner", 5}};

class WorkQueue;

class WorkItem : public bus::PublishListener {
 public:
  WorkItem(const char* name, QueueId queue);
  virtual ~WorkItem();
  WorkItem(const WorkItem&) = delete;
  WorkItem& operator=(const WorkItem&) = delete;

  // Thread-safe; a second call before the item ran is coalesced (and counted).
  void ScheduleNow();
  // Runs every interval_us, first after delay_us (0: one interval from now).
  bool ScheduleOnInterval(uint64_t interval_us, uint64_t delay_us = 0);
  void ScheduleClear();
  // The period an item run on publish should keep (e.g. one IMU sample), so its start-to-start
  // jitter is measured; timer items use their interval.
  void set_nominal_interval_us(uint64_t period_us) { nominal_interval_us_ = period_us; }
  uint64_t nominal_interval_us() const {
    return nominal_interval_us_ ? nominal_interval_us_ : timer_period_us_;
  }
  // Runs this item whenever a topic instance is published (a callback subscription).
  bool ScheduleOnPublish(bus::TopicBufferBase& topic, int instance = 0);

  const char* name() const { return name_; }
  QueueId queue() const { return queue_; }
  const RunStats& stats() const { return stats_; }
  uint64_t interval_us() const { return interval_us_; }

  void on_publish() override { ScheduleNow(); }

 protected:
  virtual void Run() = 0;

 private:
  friend class WorkQueue;
  static constexpr int kMaxCallbackTopics = 4;
  const char* name_;
  QueueId queue_;
  std::atomic<bool> pending_{false};
  WorkItem* next_ = nullptr;  // pending list link (guarded by the queue mutex)
  uint64_t interval_us_ = 0;  // 0: not on a timer
  uint64_t nominal_interval_us_ = 0;
  uint64_t timer_period_us_ = 0;  // the last interval, kept after ScheduleClear for the table
  uint64_t next_due_us_ = 0;      // timer deadline (guarded by the queue mutex)
  uint64_t ready_since_us_ = 0;   // when it became ready, for the latency histogram
  RunStats stats_;
  std::array<bus::TopicBufferBase*, kMaxCallbackTopics> cb_topics_{};
  std::array<int, kMaxCallbackTopics> cb_instances_{};
};

class WorkQueue {
 public:
  static constexpr int kMaxTimers = 16;
  static constexpr int kMaxItems = 32;

  explicit WorkQueue(const QueueConfig& cfg) : cfg_(cfg) {}
  struct ThreadStart {
    bool sched_fifo_ok;
    bool pin_ok;
  };
  const char* name() const { return cfg_.name; }
  const QueueConfig& config() const { return cfg_; }

  // --- used by WorkItem
  void schedule(WorkItem* item);
  bool add_timer(WorkItem* item, uint64_t first_due_us);
  void remove(WorkItem* item);
  bool attach(WorkItem* item);
  void detach(WorkItem* item);

  // --- lockstep execution (called by the manager on the simulator thread)
  uint64_t next_due_us();  // UINT64_MAX when no timer
  void fire_due_timers(uint64_t now_us);
  bool run_one();  // runs the first ready item; false if none

  // --- threaded execution
  ThreadStart start_thread(bool realtime, int cpu);
  void stop_thread();

  // Items attached to this queue (for the status table).
  int item_count() const { return item_count_; }
  WorkItem* item(int i) const { return items_[i]; }

 private:
  void thread_main();
  static void run_item(WorkItem* it, uint64_t ready_since_us);
  WorkItem* pop_locked();
  void fire_due_timers_locked(uint64_t now_us);
  uint64_t next_due_locked() const;

  QueueConfig cfg_;
  std::mutex mutex_;
  std::condition_variable cv_;
  WorkItem* head_ = nullptr;
  WorkItem* tail_ = nullptr;
  std::array<WorkItem*, kMaxTimers> timers_{};
  std::array<WorkItem*, kMaxItems> items_{};
  int item_count_ = 0;
  std::thread thread_;
  std::atomic<bool> running_{false};
};

struct ThreadOptions {
  bool realtime = false;                                     // SCHED_FIFO priorities + mlockall
  std::array<int, kQueueCount> cpu{-1, -1, -1, -1, -1, -1};  // CPU to pin each queue to, -1: any
};

// What start_threads could not grant (each also reported on stderr).
struct StartResult {
  int sched_fifo_refused = 0;  // queues left at normal priority
  int pin_failed = 0;          // queues whose CPU pinning failed (no such CPU, not permitted)
  bool mlock_failed = false;
};

// A work item's statistics at one moment, for the status table and the status topic.
struct StatusRow {
  const char* queue;
  const char* item;
  double nominal_rate_hz;   // from the interval or nominal period (0: event-driven)
  double measured_rate_hz;  // runs per second between the first and the last start
  uint64_t runs;
  double run_mean_us;
  double run_max_us;
  double latency_p99_us;  // start minus due (timer) or ready time
  double jitter_p99_us;   // |period - nominal period|; 0 without a nominal
  double jitter_max_us;
  uint64_t deadline_misses;
  uint64_t coalesced;
};

class WorkQueueManager {
 public:
  static WorkQueueManager& instance();
  WorkQueue& queue(QueueId id) { return *queues_[static_cast<int>(id)]; }

  // Lockstep: advance the simulated clock to t_us, running every item that becomes due
  // on the way at its due time (highest-priority queue first). Requires time::enable_lockstep.
  void advance_to(time::Micros t_us);
  // Runs everything ready now (highest-priority queue first) without moving time.
  void run_ready();

  // Threaded mode: one thread per queue, SCHED_FIFO at the queue's priority and mlockall when
  // opt.realtime, pinned where opt.cpu says.
  StartResult start_threads(const ThreadOptions& opt);
  void stop_threads();
  bool threads_running() const { return threads_running_; }

  // One row per work item of every queue, highest-priority queue first; returns the count
  // (at most max_rows).
  int collect_status(StatusRow* rows, int max_rows) const;
  // Writes the status table (one line per item: queue, item, measured rate, runs, mean/max run
  // time, p99 start latency, p99 and max period jitter, deadline misses, coalesced); returns its
  // length.
  int format_status(char* buf, int size) const;

 private:
  WorkQueueManager();
  std::array<WorkQueue*, kQueueCount> queues_{};
  bool threads_running_ = false;
};

}  // namespace apflight::wq
