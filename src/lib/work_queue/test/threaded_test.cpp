// SPDX-License-Identifier: BSD-3-Clause
// Threaded (real-time clock) mode: items run on their queue's thread. Waits on a condition
// variable with a bounded timeout; never sleeps.
#include <gtest/gtest.h>

#include <sched.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "work_queue/work_queue.hpp"

using namespace apflight;

namespace {
struct Counter final : wq::WorkItem {
  explicit Counter(wq::QueueId q) : WorkItem("counter", q) {}
  void Run() override {
    std::lock_guard<std::mutex> lock(m);
    ++runs;
    thread_id = std::this_thread::get_id();
    cv.notify_all();
  }
  bool wait_for_runs(int n) {
    std::unique_lock<std::mutex> lock(m);
    return cv.wait_for(lock, std::chrono::seconds(10), [&] { return runs >= n; });
  }
  std::mutex m;
  std::condition_variable cv;
  int runs = 0;
  std::thread::id thread_id;
};
}  // namespace

TEST(ThreadedWorkQueue, IntervalAndImmediateItemsRunOnTheQueueThread) {
  ASSERT_FALSE(time::lockstep_enabled());
  auto& mgr = wq::WorkQueueManager::instance();
  Counter periodic(wq::QueueId::kRateCtrl);
  Counter immediate(wq::QueueId::kLpDefault);
  mgr.start_threads(wq::ThreadOptions{});
  periodic.ScheduleOnInterval(1000);  // 1 kHz
  immediate.ScheduleNow();
  EXPECT_TRUE(periodic.wait_for_runs(50));
  EXPECT_TRUE(immediate.wait_for_runs(1));
  periodic.ScheduleClear();
  mgr.stop_threads();
  EXPECT_NE(periodic.thread_id, std::this_thread::get_id());
  EXPECT_NE(periodic.thread_id, immediate.thread_id);
  EXPECT_GE(periodic.stats().runs, 50u);
}

namespace {
struct CpuRecorder final : wq::WorkItem {
  explicit CpuRecorder(wq::QueueId q) : WorkItem("cpu_recorder", q) {}
  void Run() override {
    std::lock_guard<std::mutex> lock(m);
    cpu = sched_getcpu();
    ran = true;
    cv.notify_all();
  }
  bool wait_for_run() {
    std::unique_lock<std::mutex> lock(m);
    return cv.wait_for(lock, std::chrono::seconds(10), [&] { return ran; });
  }
  std::mutex m;
  std::condition_variable cv;
  bool ran = false;
  int cpu = -1;
};
}  // namespace

TEST(ThreadedWorkQueue, QueuesRunOnTheirPinnedCpuAndABadCpuIsReported) {
  auto& mgr = wq::WorkQueueManager::instance();
  cpu_set_t allowed;
  ASSERT_EQ(sched_getaffinity(0, sizeof(allowed), &allowed), 0);
  int last_cpu = -1;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &allowed)) last_cpu = c;
  }
  ASSERT_GE(last_cpu, 0);
  wq::ThreadOptions opt;
  opt.cpu[static_cast<int>(wq::QueueId::kMpc)] = last_cpu;
  opt.cpu[static_cast<int>(wq::QueueId::kLogger)] = CPU_SETSIZE + 1;  // no such CPU
  CpuRecorder pinned(wq::QueueId::kMpc);
  const wq::StartResult r = mgr.start_threads(opt);
  pinned.ScheduleNow();
  ASSERT_TRUE(pinned.wait_for_run());
  mgr.stop_threads();
  EXPECT_EQ(pinned.cpu, last_cpu);
  EXPECT_EQ(r.pin_failed, 1);
  EXPECT_EQ(r.sched_fifo_refused, 0);  // not asked for
}
