// SPDX-License-Identifier: BSD-3-Clause
// The status publisher and the WQ_* parameters. Driven by the lockstep clock (the module is
// started as on a board, ctx.lockstep = false, but time only moves when the test says so),
// so every figure is exact.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "work_queue/work_queue.hpp"
#include "work_queue_status/thread_options.hpp"

using namespace apflight;

namespace {
class Tick final : public wq::WorkItem {
 public:
  Tick() : WorkItem("tick_400hz", wq::QueueId::kRateCtrl) {}
  void Run() override {}
};
}  // namespace

TEST(WorkQueueStatus, PublishesEveryItemsStatisticsAtItsRate) {
  time::enable_lockstep(0);
  ASSERT_EQ(param::set(param::Id::WQ_STATUS_HZ, 2.0), param::SetResult::kOk);
  module::Module* m = module::find("work_queue_status");
  ASSERT_NE(m, nullptr);
  module::StartContext ctx;
  ctx.lockstep = false;  // as on a board; the lockstep clock only makes the test exact
  ASSERT_TRUE(m->start(ctx));
  Tick tick;
  ASSERT_TRUE(tick.ScheduleOnInterval(2500));
  bus::Subscription<msg::WorkQueueStatus> sub{0};

  wq::WorkQueueManager::instance().advance_to(time::now_us() + 1000000);  // 1 s: two rounds
  int tick_msgs = 0, status_msgs = 0;
  msg::WorkQueueStatus s{}, last_tick{};
  while (sub.update(&s)) {
    ASSERT_NE(std::memchr(s.item, '\0', sizeof(s.item)), nullptr);
    if (std::string(s.item) == "tick_400hz") {
      ++tick_msgs;
      last_tick = s;
    }
    if (std::string(s.item) == "work_queue_status") ++status_msgs;
  }
  EXPECT_EQ(tick_msgs, 2);
  EXPECT_EQ(status_msgs, 2);
  EXPECT_STREQ(last_tick.queue, "rate_ctrl");
  EXPECT_FLOAT_EQ(last_tick.nominal_rate_hz, 400.0f);
  EXPECT_NEAR(last_tick.rate_hz, 400.0f, 0.01f);
  EXPECT_EQ(last_tick.runs, 400u);  // the second round runs after the tick due at t = 1 s
  EXPECT_EQ(last_tick.deadline_misses, 0u);
  EXPECT_LE(last_tick.jitter_p99_us, 8.0f);  // exact clock: every period in the first bucket
  tick.ScheduleClear();
  m->stop();
}

TEST(WorkQueueStatus, ThreadOptionsFollowTheCpuParameters) {
  ASSERT_EQ(param::set(param::Id::WQ_CPU_RATE, 3.0), param::SetResult::kOk);
  ASSERT_EQ(param::set(param::Id::WQ_CPU_MPC, 1.0), param::SetResult::kOk);
  ASSERT_EQ(param::set(param::Id::WQ_INNER_HZ, 250.0), param::SetResult::kOk);
  const wq::ThreadOptions opt = work_queue_status::thread_options_from_params(true);
  EXPECT_TRUE(opt.realtime);
  EXPECT_EQ(opt.cpu[static_cast<int>(wq::QueueId::kRateCtrl)], 3);
  EXPECT_EQ(opt.cpu[static_cast<int>(wq::QueueId::kMpc)], 1);
  EXPECT_EQ(opt.cpu[static_cast<int>(wq::QueueId::kEstimator)], -1);
  EXPECT_EQ(work_queue_status::inner_loop_period_us(), 4000u);
  EXPECT_NE(param::set(param::Id::WQ_CPU_LOG, -2.0), param::SetResult::kOk);
  param::reset_all_to_defaults();
}
