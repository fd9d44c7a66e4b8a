// SPDX-License-Identifier: BSD-3-Clause
#include "aero_estimator/low_speed_disturbance.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::aero_estimator {

bool valid(const LowSpeedDisturbanceParams& p) {
  const double v[] = {p.sample_period_s, p.time_constant_s, p.gain,
                      p.full_speed_mps,  p.zero_speed_mps,  p.max_accel_mps2};
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return p.sample_period_s > 0.0 && p.time_constant_s > 0.0 && p.gain >= 0.0 && p.gain <= 1.0 &&
         p.full_speed_mps >= 0.0 && p.zero_speed_mps > p.full_speed_mps && p.max_accel_mps2 >= 0.0;
}

LowSpeedDisturbance::LowSpeedDisturbance(const LowSpeedDisturbanceParams& params)
    : p_(params), params_ok_(valid(params)) {}

Eigen::Vector3d LowSpeedDisturbance::update(const Eigen::Vector3d& specific_force_b_mps2,
                                            const Eigen::Quaterniond& attitude,
                                            const Eigen::Vector3d& velocity_ned_mps,
                                            double cz_per_m) {
  if (!params_ok_) return Eigen::Vector3d::Zero();
  const double speed = velocity_ned_mps.norm();
  const Eigen::Vector3d unexplained_b(0.0, specific_force_b_mps2.y(),
                                      specific_force_b_mps2.z() - cz_per_m * speed * speed);
  const Eigen::Vector3d unexplained = attitude.normalized() * unexplained_b;
  if (unexplained.allFinite()) {
    const double k = std::min(p_.sample_period_s / p_.time_constant_s, 1.0);
    filtered_ += k * (unexplained - filtered_);
  }
  if (!std::isfinite(speed)) return Eigen::Vector3d::Zero();
  const double weight =
      std::clamp((p_.zero_speed_mps - speed) / (p_.zero_speed_mps - p_.full_speed_mps), 0.0, 1.0);
  Eigen::Vector3d d = p_.gain * weight * filtered_;
  const double n = d.norm();
  if (n > p_.max_accel_mps2) d *= p_.max_accel_mps2 / n;
  return d;
}

}  // namespace apflight::aero_estimator
