// SPDX-License-Identifier: BSD-3-Clause
#include "commander/battery_warning.hpp"

#include <cmath>

namespace apflight::commander {

const char* to_string(BatteryWarning w) {
  switch (w) {
    case BatteryWarning::kNone: return "ok";
    case BatteryWarning::kLow: return "low";
    case BatteryWarning::kCritical: return "critical";
  }
  return "?";
}

bool BatteryWarningLatch::update(double remaining, double low_threshold,
                                 double critical_threshold) {
  if (!std::isfinite(remaining)) return false;
  const BatteryWarning now = remaining <= critical_threshold ? BatteryWarning::kCritical
                             : remaining <= low_threshold    ? BatteryWarning::kLow
                                                             : BatteryWarning::kNone;
  if (now <= level_) return false;
  level_ = now;
  return true;
}

}  // namespace apflight::commander
