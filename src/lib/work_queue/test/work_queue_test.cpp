// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <array>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "time/clock.hpp"
#include "work_queue/work_queue.hpp"

using namespace apflight;
using wq::QueueId;
using wq::WorkQueueManager;

namespace {

struct Event {
  const char* who;
  uint64_t t_us;
};

struct Trace {
  std::array<Event, 4096> events{};
  int n = 0;
  void add(const char* who) {
    if (n < static_cast<int>(events.size())) events[n++] = {who, time::now_us()};
  }
};

class Recorder final : public wq::WorkItem {
 public:
  Recorder(const char* name, QueueId q, Trace* trace) : WorkItem(name, q), trace_(trace) {}
  void Run() override { trace_->add(name()); }

 private:
  Trace* trace_;
};

class LockstepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    time::enable_lockstep(0);
    start_ = time::now_us();
  }
  uint64_t start_ = 0;
};

}  // namespace

TEST_F(LockstepTest, IntervalItemsRunAtTheirExactDueTimes) {
  Trace trace;
  Recorder fast("fast", QueueId::kRateCtrl, &trace);
  Recorder slow("slow", QueueId::kMpc, &trace);
  fast.ScheduleOnInterval(2500);   // 400 Hz
  slow.ScheduleOnInterval(20000);  // 50 Hz
  WorkQueueManager::instance().advance_to(start_ + 1000000);
  int n_fast = 0, n_slow = 0;
  uint64_t last_fast = start_;
  for (int i = 0; i < trace.n; ++i) {
    const Event& e = trace.events[i];
    if (e.who == fast.name()) {
      ++n_fast;
      EXPECT_EQ(e.t_us - last_fast, 2500u);
      last_fast = e.t_us;
    } else {
      ++n_slow;
      EXPECT_EQ((e.t_us - start_) % 20000, 0u);
    }
  }
  EXPECT_EQ(n_fast, 400);
  EXPECT_EQ(n_slow, 50);
  EXPECT_EQ(fast.stats().deadline_misses, 0u);
  EXPECT_EQ(fast.stats().runs, 400u);
  fast.ScheduleClear();
  slow.ScheduleClear();
}

TEST_F(LockstepTest, HigherPriorityQueueRunsFirstAtTheSameInstant) {
  Trace trace;
  Recorder low("low", QueueId::kLpDefault, &trace);
  Recorder high("high", QueueId::kRateCtrl, &trace);
  Recorder mid("mid", QueueId::kMpc, &trace);
  low.ScheduleOnInterval(1000);
  mid.ScheduleOnInterval(1000);
  high.ScheduleOnInterval(1000);
  WorkQueueManager::instance().advance_to(start_ + 3000);
  ASSERT_EQ(trace.n, 9);
  for (int k = 0; k < 3; ++k) {
    EXPECT_STREQ(trace.events[3 * k + 0].who, "high");
    EXPECT_STREQ(trace.events[3 * k + 1].who, "mid");
    EXPECT_STREQ(trace.events[3 * k + 2].who, "low");
  }
  low.ScheduleClear();
  mid.ScheduleClear();
  high.ScheduleClear();
}

TEST_F(LockstepTest, SameQueueRunsInFifoOrderAndCoalesces) {
  Trace trace;
  Recorder a("a", QueueId::kLpDefault, &trace);
  Recorder b("b", QueueId::kLpDefault, &trace);
  b.ScheduleNow();
  a.ScheduleNow();
  a.ScheduleNow();  // coalesced with the pending run
  WorkQueueManager::instance().run_ready();
  ASSERT_EQ(trace.n, 2);
  EXPECT_STREQ(trace.events[0].who, "b");
  EXPECT_STREQ(trace.events[1].who, "a");
  EXPECT_EQ(a.stats().coalesced, 1u);
}

// A publisher on one queue wakes a callback subscriber on another; the subscriber runs at
// the same simulated instant, before time moves on (the IMU -> rate controller pattern).
TEST_F(LockstepTest, PublishWakesCallbackSubscriberBeforeTimeAdvances) {
  struct Publisher final : wq::WorkItem {
    Publisher() : WorkItem("pub", QueueId::kEstimator) {}
    void Run() override {
      msg::ParameterUpdate m{};
      m.timestamp = time::now_us();
      m.instance = ++count;
      pub.publish(m);
    }
    bus::Publication<msg::ParameterUpdate> pub{0};
    uint32_t count = 0;
  } publisher;
  struct Subscriber final : wq::WorkItem {
    Subscriber() : WorkItem("sub", QueueId::kRateCtrl) {}
    void Run() override {
      msg::ParameterUpdate m{};
      while (sub.update(&m)) {
        ++received;
        if (m.timestamp != time::now_us()) ++late;
      }
    }
    bus::Subscription<msg::ParameterUpdate> sub{0};
    int received = 0, late = 0;
  } subscriber;
  msg::ParameterUpdate drain{};
  subscriber.sub.copy(&drain);
  ASSERT_TRUE(subscriber.ScheduleOnPublish(bus::topic_storage<msg::ParameterUpdate>(), 0));
  publisher.ScheduleOnInterval(2500);
  WorkQueueManager::instance().advance_to(start_ + 100000);
  EXPECT_EQ(subscriber.received, 40);
  EXPECT_EQ(subscriber.late, 0);
  publisher.ScheduleClear();
}

TEST_F(LockstepTest, TwoRunsGiveTheSameTrace) {
  auto run = [](Trace* trace) {
    Recorder a("a", QueueId::kRateCtrl, trace);
    Recorder b("b", QueueId::kEstimator, trace);
    Recorder c("c", QueueId::kMpc, trace);
    const uint64_t t0 = time::now_us();
    a.ScheduleOnInterval(2500, 100);
    b.ScheduleOnInterval(3300, 700);
    c.ScheduleOnInterval(20000, 1);
    WorkQueueManager::instance().advance_to(t0 + 500000);
    for (int i = 0; i < trace->n; ++i) trace->events[i].t_us -= t0;
    a.ScheduleClear();
    b.ScheduleClear();
    c.ScheduleClear();
  };
  Trace t1, t2;
  run(&t1);
  run(&t2);
  ASSERT_EQ(t1.n, t2.n);
  ASSERT_GT(t1.n, 300);
  for (int i = 0; i < t1.n; ++i) {
    EXPECT_STREQ(t1.events[i].who, t2.events[i].who);
    EXPECT_EQ(t1.events[i].t_us, t2.events[i].t_us);
  }
  (void)start_;
}

// A queue starved for 5.5 periods fires its late timer once and counts the skipped periods.
TEST_F(LockstepTest, LateTimersCountMissedPeriodsAndRealign) {
  Trace trace;
  Recorder r("late", QueueId::kLpDefault, &trace);
  r.ScheduleOnInterval(1000);
  auto& q = WorkQueueManager::instance().queue(QueueId::kLpDefault);
  q.fire_due_timers(start_ + 5500);
  WorkQueueManager::instance().run_ready();
  EXPECT_EQ(trace.n, 1);
  EXPECT_EQ(r.stats().deadline_misses, 4u);   // periods due at 2000..5000 were skipped
  EXPECT_EQ(q.next_due_us(), start_ + 6000);  // back on the 1 ms grid
  r.ScheduleClear();
  EXPECT_EQ(q.next_due_us(), UINT64_MAX);
}

TEST_F(LockstepTest, StatusTableListsItems) {
  Trace trace;
  Recorder r("status_item", QueueId::kMpc, &trace);
  r.ScheduleOnInterval(20000);
  WorkQueueManager::instance().advance_to(start_ + 100000);
  char buf[4096];
  const int n = WorkQueueManager::instance().format_status(buf, sizeof(buf));
  ASSERT_GT(n, 0);
  EXPECT_NE(std::string(buf).find("status_item"), std::string::npos);
  EXPECT_NE(std::string(buf).find("50.0"), std::string::npos);
  r.ScheduleClear();
}

TEST(RunStats, JitterIsTheDeviationOfThePeriodFromTheNominal) {
  wq::RunStats s;
  // 400 Hz nominal; 100 periods: 98 exact, one 40 us late, one 300 us early.
  uint64_t t = 1000;
  s.record_run(t, 0, 1000, 2500);
  for (int i = 0; i < 100; ++i) {
    const uint64_t period = i == 10 ? 2540 : (i == 20 ? 2200 : 2500);
    t += period;
    s.record_run(t, 0, 1000, 2500);
  }
  EXPECT_EQ(s.jitter.total(), 100u);            // the first run has no period
  EXPECT_EQ(s.jitter_quantile_us(0.98), 8.0);   // exact periods: the first bucket
  EXPECT_EQ(s.jitter_quantile_us(0.99), 48.0);  // 40 us lands in [40, 48)
  EXPECT_EQ(s.jitter_quantile_us(1.0), 304.0);  // 300 us in [296, 304)
  EXPECT_EQ(s.jitter.max_us(), 300u);
  EXPECT_NEAR(s.measured_rate_hz(), 100.0 * 1e6 / static_cast<double>(t - 1000), 1e-9);
  EXPECT_DOUBLE_EQ(s.mean_run_us(), 1.0);

  wq::RunStats no_nominal;
  no_nominal.record_run(0, 0, 1, 0);
  no_nominal.record_run(2500, 0, 1, 0);
  EXPECT_EQ(no_nominal.jitter.total(), 0u);
}

TEST_F(LockstepTest, CallbackItemsAreMeasuredAgainstTheirNominalPeriod) {
  Trace trace;
  Recorder r("on_publish", QueueId::kEstimator, &trace);
  r.set_nominal_interval_us(2500);
  EXPECT_EQ(r.nominal_interval_us(), 2500u);
  // Published every 2.5 ms except once 1 ms late (and so 1 ms early the period after).
  uint64_t t = start_;
  for (int i = 0; i < 200; ++i) {
    t += 2500;
    const uint64_t at = i == 100 ? t + 1000 : t;
    WorkQueueManager::instance().advance_to(at);
    r.ScheduleNow();
    WorkQueueManager::instance().run_ready();
  }
  EXPECT_EQ(r.stats().runs, 200u);
  EXPECT_EQ(r.stats().jitter.total(), 199u);
  EXPECT_EQ(r.stats().jitter_quantile_us(0.98), 8.0);
  EXPECT_EQ(r.stats().jitter_quantile_us(1.0), 1008.0);
  char buf[4096];
  WorkQueueManager::instance().format_status(buf, sizeof(buf));
  EXPECT_NE(std::string(buf).find("p99jit_us"), std::string::npos);
}

TEST_F(LockstepTest, ACallbackItemStartedAfterItsNextInputWasDueIsADeadlineMiss) {
  Trace trace;
  Recorder r("late_reader", QueueId::kEstimator, &trace);
  r.set_nominal_interval_us(2500);
  r.ScheduleNow();
  time::set_lockstep_time(start_ + 2000);  // runs 2 ms after its input: in time
  WorkQueueManager::instance().run_ready();
  EXPECT_EQ(r.stats().deadline_misses, 0u);
  r.ScheduleNow();
  time::set_lockstep_time(start_ + 5000);  // 3 ms: the next input was due
  WorkQueueManager::instance().run_ready();
  EXPECT_EQ(r.stats().runs, 2u);
  EXPECT_EQ(r.stats().deadline_misses, 1u);
}
