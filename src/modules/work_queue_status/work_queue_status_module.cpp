// SPDX-License-Identifier: BSD-3-Clause
// work_queue_status: publishes every work item's run-time statistics as work_queue_status
// (one message per item, every 1/WQ_STATUS_HZ) from the lowest-priority queue, so the logger
// records them and a ground station can watch them. The numbers are wall-clock measurements:
// in lockstep SITL the module does not start (they would make the log non-deterministic).
#include <cmath>
#include <cstring>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "work_queue/work_queue.hpp"

namespace apflight::work_queue_status {

class WorkQueueStatusModule final : public module::Module, public wq::WorkItem {
 public:
  WorkQueueStatusModule() : WorkItem("work_queue_status", wq::QueueId::kLpDefault) {}
  const char* name() const override { return "work_queue_status"; }

  bool start(const module::StartContext& ctx) override {
    if (ctx.lockstep) return true;
    const double rate_hz = param::get(param::Id::WQ_STATUS_HZ);
    return ScheduleOnInterval(static_cast<uint64_t>(std::lround(1e6 / rate_hz)));
  }
  void stop() override { ScheduleClear(); }

  void print_status(std::FILE* out) const override {
    std::fprintf(out, "work_queue_status: %llu messages, %llu not published\n",
                 static_cast<unsigned long long>(published_),
                 static_cast<unsigned long long>(failed_));
  }

 private:
  void Run() override {
    const int n = wq::WorkQueueManager::instance().collect_status(rows_, kMaxRows);
    const uint64_t now = time::now_us();
    for (int i = 0; i < n; ++i) {
      const wq::StatusRow& r = rows_[i];
      msg::WorkQueueStatus m{};
      m.timestamp = now;
      copy_name(m.queue, sizeof(m.queue), r.queue);
      copy_name(m.item, sizeof(m.item), r.item);
      m.nominal_rate_hz = static_cast<float>(r.nominal_rate_hz);
      m.rate_hz = static_cast<float>(r.measured_rate_hz);
      m.runs = r.runs;
      m.run_mean_us = static_cast<float>(r.run_mean_us);
      m.run_max_us = static_cast<float>(r.run_max_us);
      m.latency_p99_us = static_cast<float>(r.latency_p99_us);
      m.jitter_p99_us = static_cast<float>(r.jitter_p99_us);
      m.jitter_max_us = static_cast<float>(r.jitter_max_us);
      m.deadline_misses = r.deadline_misses;
      m.coalesced = r.coalesced;
      if (pub_.publish(m)) {
        ++published_;
      } else {
        ++failed_;
      }
    }
  }

  static void copy_name(char* dst, std::size_t size, const char* src) {
    std::strncpy(dst, src, size - 1);
    dst[size - 1] = '\0';
  }

  static constexpr int kMaxRows = 32;  // the topic's queue length: one status round fits
  wq::StatusRow rows_[kMaxRows]{};
  bus::Publication<msg::WorkQueueStatus> pub_{0};
  uint64_t published_ = 0;
  uint64_t failed_ = 0;
};

}  // namespace apflight::work_queue_status

APFLIGHT_MODULE(work_queue_status, apflight::work_queue_status::WorkQueueStatusModule)
