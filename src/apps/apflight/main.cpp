// SPDX-License-Identifier: BSD-3-Clause
// apflight: the flight stack on a companion computer. Loads the board parameters, starts the
// board's modules on real-time work queues (SCHED_FIFO, mlockall, WQ_CPU_* pinning), and runs
// until SIGINT/SIGTERM. SIGUSR1 prints the work-queue status table (rate, run time, latency,
// jitter, deadline misses) on demand; it is printed at exit too, and logged as
// work_queue_status.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include "cli/cli_parse.hpp"

#include <csignal>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "module/module.hpp"
#include "param/param.hpp"
#include "work_queue/work_queue.hpp"
#include "work_queue_status/status_json.hpp"
#include "work_queue_status/thread_options.hpp"

#ifndef APFLIGHT_DEFAULT_PARAMS
#define APFLIGHT_DEFAULT_PARAMS ""
#endif

namespace {
volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_print_status = 0;
void on_signal(int) {
  g_stop = 1;
}
void on_status_signal(int) {
  g_print_status = 1;
}
void print_status() {
  static char status[8192];
  apflight::wq::WorkQueueManager::instance().format_status(status, sizeof(status));
  std::fputs(status, stdout);
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace apflight;
  CLI::App app{"apflight flight stack (companion computer)"};
  app.footer(
      "Exit status: 0 stopped cleanly, 1 a module failed, 2 bad input (parameters, options).");
  apflight::cli::show_defaults(app);
  std::string params_file = APFLIGHT_DEFAULT_PARAMS;
  std::string log_dir = "/var/log/apflight";
  bool realtime = true;
  bool list = false;
  app.add_option("--params", params_file, "board parameter file (YAML NAME: value)");
  app.add_option("--log-dir", log_dir, "directory for ULog files");
  std::string airframe_model_file;
  app.add_option("--airframe-model", airframe_model_file,
                 "aerodynamic model file for the prior-based baselines (CTL_CONTROLLER >= 2)");
  std::string mavlink_serial;
  app.add_option("--mavlink-serial", mavlink_serial,
                 "serial device of the MAVLink link (telemetry radio), at MAV_SER_BAUD")
      ->check(CLI::ExistingPath);
  std::string hitl_device;
  app.add_option("--hitl", hitl_device,
                 "sensors and motors over the HITL link: the serial device to apflight-sitl "
                 "--hitl (at HIL_SER_BAUD) or udp:HOST:PORT (boards with CONFIG_BOARD_IO_HITL)");
  std::string status_json_file;
  app.add_option("--status-json", status_json_file,
                 "at exit, also write the work-queue status table to this file as JSON");
  std::vector<std::string> param_overrides;
  app.add_option("--param", param_overrides, "NAME=VALUE parameter override (repeatable)");
  app.add_flag("!--no-realtime", realtime, "run the work queues at normal priority");
  app.add_flag("--list-modules", list, "print the modules of this board and exit");
  if (const int rc = apflight::cli::parse(app, argc, argv); rc != apflight::cli::kNotDone)
    return rc;

  if (list) {
    for (int i = 0; i < module::kModuleCount; ++i) std::printf("%s\n", module::kModules[i].name);
    return 0;
  }
  std::string err;
  if (!params_file.empty() && !param::load_file(params_file, &err)) {
    std::fprintf(stderr, "apflight: %s\n", err.c_str());
    return 2;
  }
  for (const std::string& kv : param_overrides) {
    if (!param::set_from_assignment(kv, &err)) {
      std::fprintf(stderr, "apflight: --param %s: %s\n", kv.c_str(), err.c_str());
      return 2;
    }
  }
  if (!hitl_device.empty() && module::find("hitl") == nullptr) {
    std::fprintf(stderr, "apflight: --hitl: this board has no HITL link (CONFIG_BOARD_IO_HITL)\n");
    return 2;
  }
  module::StartContext ctx;
  ctx.output_dir = log_dir.c_str();
  ctx.lockstep = false;
  ctx.airframe_model_file = airframe_model_file.c_str();
  ctx.mavlink_serial_device = mavlink_serial.c_str();
  ctx.hitl_device = hitl_device.c_str();
  int failed = 0;
  for (int i = 0; i < module::kModuleCount; ++i) {
    module::Module* m = module::kModules[i].factory();
    if (!m->start(ctx)) {
      std::fprintf(stderr, "apflight: module %s failed to start\n", m->name());
      ++failed;
    }
  }
  if (failed > 0) {
    // A board missing a module it was built with is misconfigured (a link that is not there,
    // parameters a module refuses): it does not fly. What started is stopped again.
    std::fprintf(stderr, "apflight: %d module(s) failed to start: not flying\n", failed);
    for (int i = module::kModuleCount - 1; i >= 0; --i) module::kModules[i].factory()->stop();
    return 1;
  }
  const wq::ThreadOptions opt = work_queue_status::thread_options_from_params(realtime);
  wq::WorkQueueManager::instance().start_threads(opt);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGUSR1, on_status_signal);
  std::printf("apflight: %d modules running (kill -USR1 %d prints the work-queue status)\n",
              module::kModuleCount, static_cast<int>(getpid()));
  std::fflush(stdout);
  while (!g_stop) {
    pause();
    if (g_print_status) {
      g_print_status = 0;
      print_status();
    }
  }
  wq::WorkQueueManager::instance().stop_threads();
  print_status();
  if (!status_json_file.empty()) {
    std::ofstream f(status_json_file);
    f << work_queue_status::status_json().dump(2) << "\n";
    if (!f) std::fprintf(stderr, "apflight: cannot write %s\n", status_json_file.c_str());
  }
  for (int i = 0; i < module::kModuleCount; ++i)
    module::kModules[i].factory()->print_status(stdout);
  for (int i = module::kModuleCount - 1; i >= 0; --i) module::kModules[i].factory()->stop();
  return 0;
}
