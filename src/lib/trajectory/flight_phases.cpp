// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory/flight_phases.hpp"

#include <algorithm>

namespace apflight::trajectory {

FlightPhaseTimes flight_phase_times(const PolyTrajectory& t, double fraction, double step_s) {
  FlightPhaseTimes p;
  const double total = t.total_duration_s();
  if (t.empty() || !(step_s > 0.0)) return p;
  const int n = static_cast<int>(total / step_s) + 1;
  for (int i = 0; i <= n; ++i)
    p.peak_speed_mps = std::max(p.peak_speed_mps, t.velocity(std::min(i * step_s, total)).norm());
  p.backward_start_s = total;
  bool first = true;
  for (int i = 0; i <= n; ++i) {
    const double s = std::min(i * step_s, total);
    if (t.velocity(s).norm() >= fraction * p.peak_speed_mps) {
      if (first) p.forward_end_s = s;
      first = false;
      p.backward_start_s = s;
    }
  }
  return p;
}

FlightPhase flight_phase_at(const FlightPhaseTimes& p, double total_s, double t_s) {
  if (t_s < 0.0 || t_s > total_s || p.peak_speed_mps < 1.0) return FlightPhase::kHover;
  if (t_s < p.forward_end_s) return FlightPhase::kForwardTransition;
  if (t_s > p.backward_start_s) return FlightPhase::kBackwardTransition;
  return FlightPhase::kLevel;
}

}  // namespace apflight::trajectory
