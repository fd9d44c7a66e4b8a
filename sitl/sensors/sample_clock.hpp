// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Fixed-rate sample schedule on the microsecond clock: samples fall on multiples of the period
// (a 400 Hz sensor samples at 0, 2500, 5000, ... us), whatever the rate the caller ticks at.
#include <cmath>
#include <cstdint>

namespace apflight::sitl::sensors {

class SampleClock {
 public:
  // rate_hz must be > 0 and <= 1 MHz (checked by the sensors' params_error functions).
  explicit SampleClock(double rate_hz)
      : period_us_(static_cast<std::uint64_t>(std::llround(1e6 / rate_hz))) {}

  // True once per period: when now_us has reached the next sample time. A caller that ticks
  // slower than the rate gets one sample per tick (missed samples are skipped, not queued).
  bool due(std::uint64_t now_us) {
    if (now_us < next_us_) return false;
    next_us_ = (now_us / period_us_ + 1) * period_us_;
    return true;
  }

  std::uint64_t period_us() const { return period_us_; }
  void reset() { next_us_ = 0; }

 private:
  std::uint64_t period_us_;
  std::uint64_t next_us_ = 0;
};

}  // namespace apflight::sitl::sensors
