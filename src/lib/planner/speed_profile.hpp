#pragma once
// Rest-to-rest trapezoidal speed profile along a path of given length: the initial guess of the
// time allocation (and of where the waypoints sit in time).
#include <algorithm>
#include <cmath>

namespace apflight::planner {

struct TrapezoidProfile {
  double length_m = 0.0;
  double cruise_mps = 0.0;  // may be below the requested speed on a short path
  double accel_mps2 = 1.0, decel_mps2 = 1.0;
  double t_accel_s = 0.0, t_cruise_s = 0.0, t_decel_s = 0.0;

  // All inputs > 0 except length_m >= 0.
  TrapezoidProfile(double length, double speed_mps, double accel, double decel)
      : length_m(length), accel_mps2(accel), decel_mps2(decel) {
    const double full = speed_mps * speed_mps * (0.5 / accel + 0.5 / decel);
    cruise_mps = length >= full ? speed_mps : std::sqrt(length / (0.5 / accel + 0.5 / decel));
    t_accel_s = cruise_mps / accel;
    t_decel_s = cruise_mps / decel;
    const double d_ramps = cruise_mps * cruise_mps * (0.5 / accel + 0.5 / decel);
    t_cruise_s = cruise_mps > 0.0 ? std::max(0.0, length - d_ramps) / cruise_mps : 0.0;
  }
  double total_s() const { return t_accel_s + t_cruise_s + t_decel_s; }
  // Distance travelled at time t (clamped to [0, total]).
  double distance_at(double t) const {
    t = std::clamp(t, 0.0, total_s());
    if (t <= t_accel_s) return 0.5 * accel_mps2 * t * t;
    const double d1 = 0.5 * accel_mps2 * t_accel_s * t_accel_s;
    if (t <= t_accel_s + t_cruise_s) return d1 + cruise_mps * (t - t_accel_s);
    const double td = total_s() - t;
    return length_m - 0.5 * decel_mps2 * td * td;
  }
};

}  // namespace apflight::planner
