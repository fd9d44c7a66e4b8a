// SPDX-License-Identifier: BSD-3-Clause
// The logger in lockstep: what it writes parses with our reader and with @foxglove/ulog and
// holds every sample at the configured rate. (Byte-identical logs across identical runs are
// checked by the SITL determinism test, which runs two fresh processes.)
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bus/topic.hpp"
#include "logger/logger.hpp"
#include "tests/support/run_command.hpp"
#include "time/clock.hpp"
#include "ulog/ulog_reader.hpp"
#include "work_queue/work_queue.hpp"

using namespace apflight;

namespace {

struct StatePublisher final : wq::WorkItem {
  StatePublisher() : WorkItem("state_pub", wq::QueueId::kEstimator) {}
  void Run() override {
    msg::VehicleState s{};
    s.timestamp = time::now_us();
    s.position_m[0] = 0.001 * static_cast<double>(n);
    s.q[0] = 1.0;
    pub.publish(s);
    if (n == 100) {
      msg::LogMessage lm{};
      lm.timestamp = s.timestamp;
      lm.severity = 6;
      std::snprintf(lm.text, sizeof(lm.text), "event at sample %d", n);
      log.publish(lm);
    }
    ++n;
  }
  bus::Publication<msg::VehicleState> pub{0};
  bus::Publication<msg::LogMessage> log{0};
  int n = 0;
};

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// One second of 400 Hz vehicle_state through the logger; returns the log file path.
std::string run_once(const std::string& dir, int* published) {
  static logger::Logger log;  // work items must outlive their queue registration
  StatePublisher pub;
  module::StartContext ctx;
  ctx.output_dir = dir.c_str();
  ctx.lockstep = true;
  EXPECT_TRUE(log.start(ctx));
  const uint64_t t0 = time::now_us();
  pub.ScheduleOnInterval(2500);
  for (uint64_t t = t0; t <= t0 + 1000000; t += 500) wq::WorkQueueManager::instance().advance_to(t);
  pub.ScheduleClear();
  log.stop();
  *published = pub.n;
  return log.file_path();
}

}  // namespace

TEST(Logger, LockstepLogIsCompleteAndReadable) {
  time::enable_lockstep(1000000);
  const std::string dir = testing::TempDir() + "/apflight_logger_test";
  std::remove((dir + "/flight_000.ulg").c_str());
  std::remove((dir + "/flight_001.ulg").c_str());
  int n1 = 0, n2 = 0;
  const std::string p1 = run_once(dir, &n1);
  EXPECT_EQ(p1, dir + "/flight_000.ulg");
  const auto bytes = read_file(p1);
  ulog::Reader r;
  std::string err;
  ASSERT_TRUE(r.parse(bytes.data(), bytes.size(), &err)) << err;
  int vs_id = -1;
  for (const auto& [id, sub] : r.subscriptions()) {
    if (sub.message_name == "vehicle_state") vs_id = id;
    EXPECT_NE(sub.message_name, "mpc_timing");  // wall-clock topic: not in lockstep logs
  }
  ASSERT_GE(vs_id, 0);
  const ulog::Format& f = *r.subscriptions().at(static_cast<uint16_t>(vs_id)).format;
  const int ipos = f.field_index("position_m");
  int count = 0;
  for (const auto& d : r.data()) {
    if (d.msg_id != vs_id) continue;
    EXPECT_NEAR(r.value(d, f.fields[ipos], 0), 0.001 * count, 1e-12);
    ++count;
  }
  EXPECT_EQ(count, n1);  // every 400 Hz sample
  ASSERT_EQ(r.log_strings().size(), 1u);
  EXPECT_EQ(r.log_strings()[0].text, "event at sample 100");
  EXPECT_TRUE(r.parameters().count("LOG_RATE_HZ"));

  // A second log in the same directory gets the next free name.
  const std::string p2 = run_once(dir, &n2);
  EXPECT_EQ(p2, dir + "/flight_001.ulg");
  EXPECT_EQ(n1, n2);

  // @foxglove/ulog reads the logger's own file.
  const char* src = std::getenv("APFLIGHT_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  std::string out;
  ASSERT_EQ(test_support::run_command(
                std::string("node ") + src + "/tools/ulog_reader/dump_ulog.js " + p1, &out),
            0)
      << out;
  const auto j = nlohmann::json::parse(out);
  const auto& sub = j["subscriptions"][std::to_string(vs_id)];
  EXPECT_EQ(sub["name"], "vehicle_state");
  EXPECT_EQ(sub["count"].get<int>(), n1);
  EXPECT_NEAR(sub["last"]["position_m"][0].get<double>(), 0.001 * (n1 - 1), 1e-12);
}
