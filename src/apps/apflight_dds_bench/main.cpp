// SPDX-License-Identifier: BSD-3-Clause
// apflight-dds-bench: figures of the DDS offboard link on this machine (loopback).
//
//   apflight-dds-bench latency [--samples 3000]
//     vehicle_state published on the bus at 400 Hz (as the estimator does) -> dds_bridge (50 Hz
//     rate tap, DDS write) -> Cyclone over loopback -> a separate receiver process. Prints the
//     publish-to-receive latency p50 / p99 / max. The publisher stamps timestamp_sample with
//     CLOCK_MONOTONIC so the receiver, on the same machine, can subtract.
//   apflight-dds-bench loop [--seconds 10]
//     A 400 Hz work item on the rate_ctrl queue (threaded, SCHED_FIFO when permitted) that
//     publishes vehicle_state; its run-time statistics without the bridge, then with the bridge
//     publishing vehicle_state at 50 Hz to three subscriber processes.
//   apflight-dds-bench flood [--rate 10000] [--seconds 30]
//     The bridge, the commander and the 400 Hz loop in this process; a second process floods
//     fmu/in/vehicle_command with half garbage (unknown code, NaN parameter), half valid
//     commands. Prints the loop statistics under the flood, what the status topic reported and
//     whether every command the bridge let through was answered (reliable acks, none lost).
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include "cli/cli_parse.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "apflight/msg/topics.hpp"
#include "apflight_gcs/gcs_link.hpp"
#include "bus/topic.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "work_queue/work_queue.hpp"

extern char** environ;

using namespace apflight;

namespace {

constexpr int kDomain = 71;

// The 400 Hz loop stand-in: on the rate_ctrl queue, publishes vehicle_state every 2.5 ms and
// does a rate-controller's worth of arithmetic.
class LoopItem final : public wq::WorkItem {
 public:
  LoopItem() : WorkItem("loop_400hz", wq::QueueId::kRateCtrl) {}

 protected:
  void Run() override {
    msg::VehicleState s{};
    s.timestamp = time::now_us();
    s.timestamp_sample = gcs::monotonic_us();
    double acc = 0.0;
    for (int i = 0; i < 200; ++i) acc += std::sin(static_cast<double>(i) * 1e-3 + phase_);
    phase_ += 1e-3;
    s.position_m[0] = acc;
    s.q[0] = 1.0;
    s.position_valid = s.velocity_valid = s.attitude_valid = true;
    pub_.publish(s);
  }

 private:
  double phase_ = 0.0;
  bus::Publication<msg::VehicleState> pub_{0};
};

// Starts this program again with args. stdout_read: if given, the child's stdout goes into a
// pipe whose read end is returned here (-1 on failure).
pid_t spawn_self(const std::vector<std::string>& args, int* stdout_read = nullptr) {
  std::vector<std::string> all = {"/proc/self/exe"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipefd[2] = {-1, -1};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (stdout_read != nullptr) {
    *stdout_read = -1;
    if (pipe(pipefd) != 0) {
      posix_spawn_file_actions_destroy(&fa);
      return -1;
    }
    posix_spawn_file_actions_adddup2(&fa, pipefd[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, pipefd[0]);
  }
  pid_t pid = -1;
  const bool ok = posix_spawn(&pid, "/proc/self/exe", &fa, nullptr, argv.data(), environ) == 0;
  posix_spawn_file_actions_destroy(&fa);
  if (stdout_read != nullptr) {
    close(pipefd[1]);
    if (ok) {
      *stdout_read = pipefd[0];
    } else {
      close(pipefd[0]);
    }
  }
  return ok ? pid : -1;
}

bool start_bridge() {
  param::set(param::Id::DDS_EN, 1.0);
  param::set(param::Id::DDS_DOMAIN, kDomain);
  module::Module* m = module::find("dds_bridge");
  module::StartContext ctx;
  return m != nullptr && m->start(ctx);
}

// Receiver process: vehicle_state latencies (or just counts) for up to duration_s.
int receiver(int samples, double duration_s) {
  gcs::GcsLink link;
  std::string err;
  if (!link.open(kDomain, "", 20.0, &err)) {
    std::fprintf(stderr, "receiver: %s\n", err.c_str());
    return 3;
  }
  std::vector<double> lat_us;
  lat_us.reserve(static_cast<std::size_t>(samples));
  link.set_observer([&](const gcs::Received& r) {
    if (r.entry->id != msg::TopicId::vehicle_state) return;
    const auto* s = static_cast<const msg::VehicleState*>(r.data);
    if (static_cast<int>(lat_us.size()) < samples)
      lat_us.push_back(static_cast<double>(r.receive_mono_us - s->timestamp_sample));
  });
  const uint64_t until = gcs::monotonic_us() + static_cast<uint64_t>(duration_s * 1e6);
  while (static_cast<int>(lat_us.size()) < samples && gcs::monotonic_us() < until) {
    link.poll();
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  std::sort(lat_us.begin(), lat_us.end());
  auto q = [&](double f) {
    return lat_us.empty()
               ? 0.0
               : lat_us[static_cast<std::size_t>(f * static_cast<double>(lat_us.size() - 1))];
  };
  std::printf("%zu %.1f %.1f %.1f\n", lat_us.size(), q(0.5), q(0.99),
              lat_us.empty() ? 0.0 : lat_us.back());
  return 0;
}

// Reads "count p50 p99 max" from a receiver's stdout pipe.
struct ReceiverResult {
  std::size_t count = 0;
  double p50 = 0, p99 = 0, max = 0;
};

int latency(int samples) {
  if (!start_bridge()) return 1;
  int child_out = -1;
  const pid_t pid = spawn_self({"receiver", "--samples", std::to_string(samples), "--duration",
                                std::to_string(samples / 50.0 + 30.0)},
                               &child_out);
  if (pid < 0) return 1;
  // Publish at 400 Hz like the estimator until the receiver is done.
  bus::Publication<msg::VehicleState> pub{0};
  auto next = std::chrono::steady_clock::now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    msg::VehicleState s{};
    s.timestamp = time::now_us();
    s.timestamp_sample = gcs::monotonic_us();
    s.position_valid = true;
    pub.publish(s);
    next += std::chrono::microseconds(2500);
    std::this_thread::sleep_until(next);
  }
  char buf[256] = {};
  const ssize_t n = read(child_out, buf, sizeof(buf) - 1);
  close(child_out);
  ReceiverResult r;
  if (n <= 0 || std::sscanf(buf, "%zu %lf %lf %lf", &r.count, &r.p50, &r.p99, &r.max) != 4) {
    std::fprintf(stderr, "latency: no result from the receiver\n");
    return 1;
  }
  std::printf(
      "vehicle_state publish -> receive (bus -> dds_bridge -> Cyclone loopback -> other "
      "process)\n");
  std::printf("  samples %zu  p50 %.0f us  p99 %.0f us  max %.0f us\n", r.count, r.p50, r.p99,
              r.max);
  module::find("dds_bridge")->stop();
  return 0;
}

void print_stats(const char* label, const wq::RunStats& s, double seconds) {
  std::printf(
      "  %-34s runs %6llu (%.1f Hz)  run mean %5.2f us  max %6.1f us  start latency "
      "p50 %4.0f us  p99 %4.0f us  misses %llu\n",
      label, static_cast<unsigned long long>(s.runs.load()),
      static_cast<double>(s.runs.load()) / seconds, s.mean_run_us(), s.max_run_us(),
      s.latency_quantile_us(0.5), s.latency_quantile_us(0.99),
      static_cast<unsigned long long>(s.deadline_misses.load()));
}

int loop(double seconds) {
  // One item per case, so each case's statistics are its own (the counters are not copyable).
  static LoopItem without_bridge;
  static LoopItem with_bridge;
  without_bridge.ScheduleOnInterval(2500);
  wq::ThreadOptions opt;
  opt.realtime = true;
  auto& mgr = wq::WorkQueueManager::instance();
  const wq::StartResult started = mgr.start_threads(opt);
  std::printf(
      "400 Hz loop on rate_ctrl (%s), %.0f s per case\n",
      started.sched_fifo_refused == 0 ? "SCHED_FIFO" : "SCHED_FIFO refused: normal priority",
      seconds);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  without_bridge.ScheduleClear();
  if (!start_bridge()) return 1;
  std::vector<pid_t> subs;
  for (int i = 0; i < 3; ++i)
    subs.push_back(spawn_self(
        {"receiver", "--samples", "100000000", "--duration", std::to_string(seconds + 25.0)}));
  std::this_thread::sleep_for(std::chrono::seconds(3));  // discovery and matching
  with_bridge.ScheduleOnInterval(2500);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  with_bridge.ScheduleClear();
  const wq::RunStats& without = without_bridge.stats();
  const wq::RunStats& with = with_bridge.stats();
  print_stats("without bridge", without, seconds);
  print_stats("bridge, 3 subscribers @ 50 Hz", with, seconds);
  char status[8192];
  mgr.format_status(status, sizeof(status));
  for (pid_t p : subs) {
    kill(p, SIGTERM);
    waitpid(p, nullptr, 0);
  }
  module::find("dds_bridge")->stop();
  mgr.stop_threads();
  return 0;
}

// The flooding process: writes rate_hz commands per second for seconds, counts the answers.
int flooder(double rate_hz, double seconds) {
  gcs::GcsLink link;
  std::string err;
  if (!link.open(kDomain, "", 20.0, &err)) {
    std::fprintf(stderr, "flooder: %s\n", err.c_str());
    return 3;
  }
  uint64_t acks = 0;
  link.set_observer([&](const gcs::Received& r) {
    if (r.entry->id == msg::TopicId::vehicle_command_ack) ++acks;
  });
  const uint64_t settle_until = gcs::monotonic_us() + 1000000;
  while (gcs::monotonic_us() < settle_until) link.poll();
  const uint64_t start = gcs::monotonic_us();
  const uint64_t end = start + static_cast<uint64_t>(seconds * 1e6);
  uint64_t sent = 0, failed = 0;
  const double nan = std::nan("");
  while (gcs::monotonic_us() < end) {
    const uint64_t due = start + static_cast<uint64_t>(static_cast<double>(sent) * 1e6 / rate_hz);
    if (gcs::monotonic_us() < due) {
      link.poll();
      continue;
    }
    uint32_t seq = 0;
    switch (sent % 4) {
      case 0: seq = link.send_command(99); break;                                     // unknown
      case 1: seq = link.send_command(msg::VehicleCommand::CMD_TAKEOFF, nan); break;  // NaN
      default: seq = link.send_command(msg::VehicleCommand::CMD_HOLD); break;         // valid
    }
    if (seq == 0) ++failed;
    ++sent;
  }
  // Drain: answers still in flight, then the final status.
  const uint64_t drain_until = gcs::monotonic_us() + 2000000;
  while (gcs::monotonic_us() < drain_until) {
    link.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const msg::DdsBridgeStatus& b = link.bridge;
  std::printf("%llu %llu %llu %u %u %u %u %u %u\n", static_cast<unsigned long long>(sent),
              static_cast<unsigned long long>(failed), static_cast<unsigned long long>(acks),
              b.samples_in, b.accepted_in, b.rejected_in, b.dropped_in, b.tap_overflows,
              b.bus_overruns);
  return 0;
}

int flood(double rate_hz, double seconds) {
  static LoopItem item;  // runs only while the flooder runs: its statistics are the flood's
  module::StartContext ctx;
  module::Module* commander = module::find("commander");
  if (commander == nullptr || !commander->start(ctx) || !start_bridge()) return 1;
  wq::ThreadOptions opt;
  opt.realtime = true;
  auto& mgr = wq::WorkQueueManager::instance();
  const wq::StartResult started = mgr.start_threads(opt);
  int child_out = -1;
  const pid_t pid = spawn_self(
      {"flooder", "--rate", std::to_string(rate_hz), "--seconds", std::to_string(seconds)},
      &child_out);
  if (pid < 0) return 1;
  item.ScheduleOnInterval(2500);
  int status = 0;
  waitpid(pid, &status, 0);
  item.ScheduleClear();
  const wq::RunStats& during = item.stats();
  char buf[512] = {};
  const ssize_t n = read(child_out, buf, sizeof(buf) - 1);
  close(child_out);
  unsigned long long sent = 0, failed = 0, acks = 0;
  unsigned in = 0, accepted = 0, rejected = 0, dropped = 0, overflows = 0, overruns = 0;
  if (n <= 0 || std::sscanf(buf, "%llu %llu %llu %u %u %u %u %u %u", &sent, &failed, &acks, &in,
                            &accepted, &rejected, &dropped, &overflows, &overruns) != 9) {
    std::fprintf(stderr, "flood: no result from the flooder\n");
    return 1;
  }
  std::printf("flood: %.0f commands/s for %.0f s (1/4 unknown code, 1/4 NaN, 1/2 valid), %s\n",
              rate_hz, seconds, started.sched_fifo_refused == 0 ? "SCHED_FIFO" : "normal priority");
  print_stats("400 Hz loop during the flood", during, seconds + 3.0);
  std::printf(
      "  sent %llu (write failures %llu); bridge took %u from DDS: %u rejected by "
      "validation, %u over the DDS_CMD_RATE budget, %u accepted\n",
      sent, failed, in, rejected, dropped, accepted);
  std::printf(
      "  commands accepted by the bridge %u, acks received %llu (%s); rate-tap overflows %u, bus "
      "overruns %u\n",
      accepted, acks, acks == accepted ? "none lost" : "LOST", overflows, overruns);
  module::find("dds_bridge")->stop();
  mgr.stop_threads();
  return acks == accepted ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"apflight DDS link figures (loopback)"};
  app.footer("Exit status: 0 measured, 1 the measurement failed, 2 bad input, 3 no DDS link.");
  apflight::cli::show_defaults(app);
  app.require_subcommand(1);
  int samples = 3000;
  double seconds = 10.0;
  double duration_s = 60.0;
  std::string dds_config;
  app.add_option("--dds-config", dds_config, "Cyclone DDS configuration file");
  app.add_subcommand("latency", "publish -> receive latency")->add_option("--samples", samples);
  app.add_subcommand("loop", "400 Hz loop statistics with and without the bridge")
      ->add_option("--seconds", seconds);
  double rate_hz = 10000.0;
  auto* fl = app.add_subcommand("flood", "inbound flood against the bridge");
  fl->add_option("--rate", rate_hz, "commands per second");
  fl->add_option("--seconds", seconds);
  auto* flr = app.add_subcommand("flooder", "internal: the flooding process");
  flr->add_option("--rate", rate_hz);
  flr->add_option("--seconds", seconds);
  auto* rx = app.add_subcommand("receiver", "internal: the receiving process");
  rx->add_option("--samples", samples);
  rx->add_option("--duration", duration_s);
  if (const int rc = apflight::cli::parse(app, argc, argv); rc != apflight::cli::kNotDone)
    return rc;
  // Loopback unless told otherwise: the repo's configuration, or --dds-config / CYCLONEDDS_URI.
  if (dds_config.empty() && std::getenv("CYCLONEDDS_URI") == nullptr)
    dds_config = std::string(APFLIGHT_SOURCE_DIR) + "/config/dds/cyclonedds_loopback.xml";
  dds::use_config_file(dds_config.c_str());
  const std::string cmd = app.get_subcommands().front()->get_name();
  if (cmd == "receiver") return receiver(samples, duration_s);
  if (cmd == "latency") return latency(samples);
  if (cmd == "flooder") return flooder(rate_hz, seconds);
  if (cmd == "flood") return flood(rate_hz, seconds);
  return loop(seconds);
}
