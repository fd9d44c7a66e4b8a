// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The flight battery's warning level from its state of charge, as PX4's BAT_LOW_THR and
// BAT_CRIT_THR set it. A level once reached stays: a pack does not recharge in flight, and the
// charge a sagging voltage reports under load would otherwise warn again and again.
#include <cstdint>

namespace apflight::commander {

enum class BatteryWarning : std::uint8_t { kNone, kLow, kCritical };
const char* to_string(BatteryWarning w);

class BatteryWarningLatch {
 public:
  // remaining 0 .. 1; not finite: no change. True when the level rose (then level() is new).
  bool update(double remaining, double low_threshold, double critical_threshold);
  BatteryWarning level() const { return level_; }

 private:
  BatteryWarning level_ = BatteryWarning::kNone;
};

}  // namespace apflight::commander
