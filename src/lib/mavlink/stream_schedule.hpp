// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// When each telemetry stream is due: a stream at rate r goes out every 1/r s on a fixed grid
// (next = previous + period, so the mean rate is exact however late a cycle runs); a cycle that
// is more than a period late skips to now instead of sending a burst.
#include <array>
#include <cstdint>

namespace apflight::mavlink {

enum class Stream : uint8_t { kHeartbeat, kSysStatus, kAttitude, kPosition, kGps, kHud, kCount };

class StreamSchedule {
 public:
  static constexpr int kCount = static_cast<int>(Stream::kCount);
  // rate_hz <= 0 (or not finite) turns the stream off.
  void set_rate(Stream s, double rate_hz, uint64_t now_us);
  // True (and the stream's next time advanced) when s is due at now_us.
  bool due(Stream s, uint64_t now_us);
  // Time until the earliest stream is due (0 if one is due now); large when all are off.
  uint64_t wait_us(uint64_t now_us) const;

 private:
  struct Entry {
    uint64_t period_us = 0;  // 0: off
    uint64_t next_us = 0;
  };
  std::array<Entry, kCount> entries_{};
};

}  // namespace apflight::mavlink
