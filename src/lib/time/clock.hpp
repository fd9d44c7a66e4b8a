// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The one time source of the stack, in microseconds since start-up.
//
// Real-time mode reads CLOCK_MONOTONIC. Lockstep mode (SITL) returns a simulated time that
// only the simulator advances, so a run is deterministic and as fast as the CPU allows.
#include <cstdint>

namespace apflight::time {

using Micros = uint64_t;

Micros now_us();

// Switches the whole process to lockstep time starting at start_us. Call before any work
// queue starts.
void enable_lockstep(Micros start_us = 0);
bool lockstep_enabled();
// Advances lockstep time (never backwards). Only the lockstep driver calls this.
void set_lockstep_time(Micros t_us);

// Age of a message stamped at stamp_us, at now_us. Saturates at 0: in real-time mode another
// thread may publish (and stamp) a message after this one read now_us; unsigned now - stamp
// would then wrap to ~584 000 years and a fresh message would look stale.
inline Micros age_us(Micros stamp_us, Micros now_us) {
  return now_us > stamp_us ? now_us - stamp_us : 0;
}

// Blocks the calling thread until now_us() >= t_us (real-time mode, absolute: no drift from
// the caller's own run time). Returns at once in lockstep mode.
void sleep_until_us(Micros t_us);

// Wall-clock monotonic nanoseconds, for measuring run times (never for control).
uint64_t wall_ns();

}  // namespace apflight::time
