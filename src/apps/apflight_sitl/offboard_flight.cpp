// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/offboard_flight.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "apflight/msg/topics.hpp"
#include "apflight_sitl/crash_check.hpp"
#include "bus/topic.hpp"
#include "work_queue/work_queue.hpp"

namespace apflight::sitl_app {

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}
}  // namespace

int run_offboard(const OffboardOptions& o, sitl::SitlVehicle& vehicle) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  auto& mgr = wq::WorkQueueManager::instance();
  bus::Subscription<msg::CommanderStatus> status_sub{0};
  msg::CommanderStatus status{};
  const uint64_t dt_us = vehicle.step_us();
  const uint64_t max_us = static_cast<uint64_t>(o.max_sim_s * 1e6);
  const bool tty = !o.quiet && isatty(STDERR_FILENO);
  const auto wall0 = std::chrono::steady_clock::now();
  const char* crash = nullptr;
  bool flown = false;  // took off at some point (an arm and disarm on the ground is no flight)
  const char* stop_reason = "time limit";
  uint64_t t_us = 0;
  uint64_t next_progress_us = 0;
  uint64_t linger_until_us = 0;
  auto pace0 = wall0;
  uint64_t pace0_us = 0;
  if (!o.quiet) {
    std::printf(
        "apflight-sitl: offboard, %.1fx real time, waiting for commands over DDS or MAVLink\n",
        o.time_factor);
    std::fflush(stdout);
  }
  for (; t_us <= max_us; t_us += dt_us) {
    if (g_stop) {
      if (linger_until_us == 0) stop_reason = "signal";
      break;
    }
    vehicle.publish_sensors(t_us);
    mgr.advance_to(t_us);
    vehicle.apply_actuators(t_us);
    status_sub.copy(&status);
    flown = flown || (status.armed && status.nav_state != msg::CommanderStatus::NAV_ARMED);
    const bool airborne = status.nav_state == msg::CommanderStatus::NAV_HOLD ||
                          status.nav_state == msg::CommanderStatus::NAV_MISSION;
    crash = crash_reason(vehicle.plant().state(), vehicle.outputs(), airborne);
    if (crash == nullptr && !vehicle.step()) crash = "plant integration failed";
    if (crash != nullptr) {
      stop_reason = "crash";
      break;
    }
    if (o.exit_after_landing && flown && !status.armed && linger_until_us == 0) {
      // Keep running briefly so the bridge sends the final state out.
      stop_reason = "landed and disarmed";
      linger_until_us = t_us + static_cast<uint64_t>(1e6 * o.time_factor);
    }
    if (tty && t_us >= next_progress_us) {
      next_progress_us = t_us + 250000;
      const auto& ps = vehicle.plant().state();
      std::fprintf(stderr, "\r  t %6.1f s  nav %u  speed %5.1f m/s  alt %5.1f m   ",
                   static_cast<double>(t_us) * 1e-6, status.nav_state, ps.velocity_ned_mps.norm(),
                   -ps.position_ned_m.z());
    }
    // Pace at the wall clock; after a stall (a loaded machine) slow down rather than catch up
    // in a burst, so that outside observers see vehicle time advance smoothly.
    const auto target = pace0 + std::chrono::microseconds(static_cast<int64_t>(
                                    static_cast<double>(t_us - pace0_us) / o.time_factor));
    const auto now = std::chrono::steady_clock::now();
    if (now - target > std::chrono::milliseconds(5)) {
      pace0 = now;
      pace0_us = t_us;
    } else {
      std::this_thread::sleep_until(target);
    }
    if (linger_until_us != 0 && t_us >= linger_until_us) break;
  }
  if (tty) std::fprintf(stderr, "\n");
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  nlohmann::json j;
  j["mode"] = "offboard";
  j["crashed"] = crash != nullptr;
  if (crash != nullptr) j["crash_reason"] = crash;
  j["stop_reason"] = stop_reason;
  j["flown"] = flown;
  j["sim_s"] = static_cast<double>(t_us) * 1e-6;
  j["wall_s"] = wall_s;
  j["final_nav_state"] = status.nav_state;
  std::ofstream(o.out + "/metrics.json") << j.dump(2) << "\n";
  if (!o.quiet) {
    std::printf("apflight-sitl: offboard flight ended (%s) after %.1f s simulated, %.1f s wall\n",
                stop_reason, static_cast<double>(t_us) * 1e-6, wall_s);
  }
  return crash != nullptr ? 1 : 0;
}

}  // namespace apflight::sitl_app
