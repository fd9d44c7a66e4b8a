// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Trapezoidal speed profile along a path of given length, from v_start to v_end (rest to rest by
// default): the initial guess of the time allocation (and of where the waypoints sit in time).
#include <algorithm>
#include <cmath>

#include "planner/planner.hpp"

namespace apflight::planner {

struct TrapezoidProfile {
  double length_m = 0.0;
  double cruise_mps = 0.0;  // peak speed; may be below the requested speed on a short path
  double accel_mps2 = 1.0, decel_mps2 = 1.0;
  double start_mps = 0.0, end_mps = 0.0;
  double t_accel_s = 0.0, t_cruise_s = 0.0, t_decel_s = 0.0;

  // All inputs > 0 except length_m, v_start, v_end >= 0; v_end reachable from v_start within
  // the length (v_end^2 <= v_start^2 + 2 accel length and the reverse with decel).
  TrapezoidProfile(double length, double speed_mps, double accel, double decel,
                   double v_start = 0.0, double v_end = 0.0)
      : length_m(length), accel_mps2(accel), decel_mps2(decel), start_mps(v_start), end_mps(v_end) {
    const double ka = 0.5 / accel, kd = 0.5 / decel;
    const double peak_sq = (length + v_start * v_start * ka + v_end * v_end * kd) / (ka + kd);
    cruise_mps = std::max({std::min(speed_mps, std::sqrt(peak_sq)), v_start, v_end});
    t_accel_s = (cruise_mps - v_start) / accel;
    t_decel_s = (cruise_mps - v_end) / decel;
    const double d_ramps = (cruise_mps * cruise_mps - v_start * v_start) * ka +
                           (cruise_mps * cruise_mps - v_end * v_end) * kd;
    t_cruise_s = cruise_mps > 0.0 ? std::max(0.0, length - d_ramps) / cruise_mps : 0.0;
  }
  double total_s() const { return t_accel_s + t_cruise_s + t_decel_s; }
  // Distance travelled at time t (clamped to [0, total]).
  double distance_at(double t) const {
    t = std::clamp(t, 0.0, total_s());
    if (t <= t_accel_s) return start_mps * t + 0.5 * accel_mps2 * t * t;
    const double d1 = start_mps * t_accel_s + 0.5 * accel_mps2 * t_accel_s * t_accel_s;
    if (t <= t_accel_s + t_cruise_s) return d1 + cruise_mps * (t - t_accel_s);
    const double td = total_s() - t;
    return length_m - end_mps * td - 0.5 * decel_mps2 * td * td;
  }
  // Time at which distance_at reaches d (bisection; d clamped to [0, length]).
  double time_at_distance(double d) const {
    double lo = 0.0, hi = total_s();
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (distance_at(mid) < d ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

// The initial guess of a scenario's time allocation: slightly inside the speed and tangential
// acceleration bounds, so the optimiser starts near feasible.
inline constexpr double kGuessSpeedFrac = 0.97, kGuessAccFrac = 0.85;
inline TrapezoidProfile initial_guess_profile(double length_m, const PlannerConfig& cfg,
                                              double v_start = 0.0, double v_end = 0.0) {
  return TrapezoidProfile(length_m, kGuessSpeedFrac * cfg.v_max_mps, kGuessAccFrac * cfg.a_max_mps2,
                          kGuessAccFrac * cfg.a_min_mps2, v_start, v_end);
}

}  // namespace apflight::planner
