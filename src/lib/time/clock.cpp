// SPDX-License-Identifier: BSD-3-Clause
#include "time/clock.hpp"

#include <atomic>
#include <cerrno>
#include <ctime>

namespace apflight::time {

namespace {
std::atomic<bool> g_lockstep{false};
std::atomic<Micros> g_sim_us{0};

uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<uint64_t>(ts.tv_nsec);
}

const uint64_t g_start_ns = monotonic_ns();
}  // namespace

Micros now_us() {
  if (g_lockstep.load(std::memory_order_relaxed)) return g_sim_us.load(std::memory_order_acquire);
  return (monotonic_ns() - g_start_ns) / 1000u;
}

void enable_lockstep(Micros start_us) {
  g_sim_us.store(start_us, std::memory_order_release);
  g_lockstep.store(true, std::memory_order_release);
}

bool lockstep_enabled() {
  return g_lockstep.load(std::memory_order_relaxed);
}

void set_lockstep_time(Micros t_us) {
  Micros cur = g_sim_us.load(std::memory_order_relaxed);
  while (t_us > cur && !g_sim_us.compare_exchange_weak(cur, t_us, std::memory_order_acq_rel)) {
  }
}

void sleep_until_us(Micros t_us) {
  if (g_lockstep.load(std::memory_order_relaxed)) return;
  const uint64_t abs_ns = g_start_ns + t_us * 1000u;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(abs_ns / 1000000000ull);
  ts.tv_nsec = static_cast<long>(abs_ns % 1000000000ull);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

uint64_t wall_ns() {
  return monotonic_ns();
}

}  // namespace apflight::time
