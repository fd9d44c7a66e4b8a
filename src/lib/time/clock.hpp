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

// Wall-clock monotonic nanoseconds, for measuring run times (never for control).
uint64_t wall_ns();

}  // namespace apflight::time
