// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/stream_schedule.hpp"

#include <cmath>

namespace apflight::mavlink {

void StreamSchedule::set_rate(Stream s, double rate_hz, uint64_t now_us) {
  Entry& e = entries_[static_cast<int>(s)];
  const uint64_t period = std::isfinite(rate_hz) && rate_hz > 0.0
                              ? static_cast<uint64_t>(std::llround(1e6 / rate_hz))
                              : 0;
  if (period == e.period_us) return;
  e.period_us = period;
  e.next_us = now_us;
}

bool StreamSchedule::due(Stream s, uint64_t now_us) {
  Entry& e = entries_[static_cast<int>(s)];
  if (e.period_us == 0 || now_us < e.next_us) return false;
  e.next_us += e.period_us;
  if (e.next_us <= now_us) e.next_us = now_us + e.period_us;  // more than a period late
  return true;
}

uint64_t StreamSchedule::wait_us(uint64_t now_us) const {
  uint64_t wait = 1'000'000;
  for (const Entry& e : entries_) {
    if (e.period_us == 0) continue;
    const uint64_t w = e.next_us > now_us ? e.next_us - now_us : 0;
    if (w < wait) wait = w;
  }
  return wait;
}

}  // namespace apflight::mavlink
