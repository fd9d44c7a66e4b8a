// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The logger module: writes a PX4 ULog file of the topics in its profile, each at its rate
// limit, from the lowest-priority work queue.
#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "logger/ring_sink.hpp"
#include "module/module.hpp"
#include "ulog/ulog_writer.hpp"
#include "work_queue/work_queue.hpp"

namespace apflight::logger {

struct ProfileEntry {
  msg::TopicId topic;
  uint32_t interval_us;  // 0: every sample (queued topics: every message)
  bool wall_clock;       // carries wall-clock measurements: left out of lockstep logs
};

class Logger final : public module::Module, public wq::WorkItem {
 public:
  static constexpr uint32_t kPollIntervalUs = 2500;  // 400 Hz: sees every IMU-rate sample

  Logger() : WorkItem("logger", wq::QueueId::kLogger) {}
  const char* name() const override { return "logger"; }
  bool start(const module::StartContext& ctx) override;
  void stop() override;
  void print_status(std::FILE* out) const override;

  const char* file_path() const { return path_; }
  uint64_t dropped_messages() const { return writer_ ? writer_->messages_dropped() : 0; }

 private:
  void Run() override;
  void write_definitions();
  void poll_topic(int index);

  struct Logged {
    ProfileEntry entry;
    uint16_t msg_id;
    uint64_t last_gen;
    uint64_t last_log_us;
  };
  static constexpr int kMaxLogged = msg::kTopicCount;
  std::array<Logged, kMaxLogged> logged_{};
  int logged_count_ = 0;
  bool lockstep_ = false;
  bool running_ = false;
  std::FILE* file_ = nullptr;
  char path_[512] = {};
  std::unique_ptr<RingSink> ring_;
  std::unique_ptr<FileSink> file_sink_;
  std::unique_ptr<ulog::Writer> writer_;
  uint64_t dropped_reported_ = 0;
  bus::Subscription<msg::LogMessage> log_sub_;
  alignas(8) std::array<std::byte, 16384> scratch_{};
};

}  // namespace apflight::logger
