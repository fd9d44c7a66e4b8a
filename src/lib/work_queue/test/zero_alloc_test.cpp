// SPDX-License-Identifier: BSD-3-Clause
// Proof that the bus and the work queues never allocate after start-up: the malloc family
// is interposed with counting versions, and 10 s of simulated flight-like traffic (a 400 Hz
// "IMU" publisher, a callback subscriber, a 50 Hz consumer, a queued topic) must count zero.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "time/clock.hpp"
#include "work_queue/work_queue.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
void count() {
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  count();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
extern "C" void* aligned_alloc(std::size_t al, std::size_t n) {
  count();
  return __libc_memalign(al, n);
}
extern "C" int posix_memalign(void** out, std::size_t al, std::size_t n) {
  count();
  *out = __libc_memalign(al, n);
  return *out ? 0 : 12;
}

using namespace apflight;

namespace {
struct Imu final : wq::WorkItem {
  Imu() : WorkItem("imu", wq::QueueId::kEstimator) {}
  void Run() override {
    msg::SensorImu m{};
    m.timestamp = time::now_us();
    m.accel_mps2[0] = 9.81f;
    pub.publish(m);
    msg::VehicleCommand c{};
    c.timestamp = m.timestamp;
    cmd.publish(c);
  }
  bus::Publication<msg::SensorImu> pub{0};
  bus::Publication<msg::VehicleCommand> cmd{0};
};
struct RateCtrl final : wq::WorkItem {
  RateCtrl() : WorkItem("rate", wq::QueueId::kRateCtrl) {}
  void Run() override {
    msg::SensorImu m{};
    while (sub.update(&m)) ++n;
    msg::VehicleCommand c{};
    while (cmd.update(&c)) ++ncmd;
  }
  bus::Subscription<msg::SensorImu> sub{0};
  bus::Subscription<msg::VehicleCommand> cmd{0};
  long n = 0, ncmd = 0;
};
struct Mpc final : wq::WorkItem {
  Mpc() : WorkItem("mpc", wq::QueueId::kMpc) {}
  void Run() override {
    msg::SensorImu m{};
    if (sub.copy(&m)) ++n;
    msg::MpcCommand c{};
    c.timestamp = time::now_us();
    pub.publish(c);
  }
  bus::Subscription<msg::SensorImu> sub{0};
  bus::Publication<msg::MpcCommand> pub{0};
  long n = 0;
};
}  // namespace

TEST(ZeroAllocation, BusAndWorkQueuesRunTenSimulatedSecondsWithoutAllocating) {
  time::enable_lockstep(time::now_us());
  Imu imu;
  RateCtrl rate;
  Mpc mpc;
  ASSERT_TRUE(rate.ScheduleOnPublish(bus::topic_storage<msg::SensorImu>(), 0));
  imu.ScheduleOnInterval(2500);
  mpc.ScheduleOnInterval(20000);
  auto& mgr = wq::WorkQueueManager::instance();
  mgr.advance_to(time::now_us() + 10000);  // warm-up: first-use statics are initialised here
  const uint64_t t0 = time::now_us();

  g_allocations.store(0);
  g_counting.store(true);
  for (uint64_t t = t0; t <= t0 + 10000000; t += 500)
    mgr.advance_to(t);  // 2 kHz physics-like steps
  g_counting.store(false);

  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GE(rate.n, 4000);
  EXPECT_GE(rate.ncmd, 4000);
  EXPECT_GE(mpc.n, 500);
  imu.ScheduleClear();
  mpc.ScheduleClear();
}

// The counter itself works (otherwise the test above could not fail).
TEST(ZeroAllocation, CounterSeesAnAllocation) {
  g_allocations.store(0);
  g_counting.store(true);
  void* volatile p = std::malloc(32);
  g_counting.store(false);
  std::free(p);
  EXPECT_EQ(g_allocations.load(), 1);
}
