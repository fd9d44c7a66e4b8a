// SPDX-License-Identifier: BSD-3-Clause
#include "rate_control/moment_observer.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::rate_control {

bool MomentObserver::configure(const MomentObserverConfig& c) {
  const double fs = c.sample_rate_hz;
  if (!std::isfinite(fs) || !(fs > 0.0)) return false;
  if (!c.inertia_kg_m2.allFinite() || (c.inertia_kg_m2.array() <= 0.0).any()) return false;
  if (!std::isfinite(c.motor_time_constant_s) || c.motor_time_constant_s < 0.0) return false;
  if (!c.limit_nm.allFinite() || (c.limit_nm.array() < 0.0).any()) return false;
  if (!std::isfinite(c.cutoff_hz) || c.cutoff_hz < 0.0 || !(c.cutoff_hz < 0.5 * fs)) return false;
  const int order = c.cutoff_hz > 0.0 ? 2 : 0;
  for (int i = 0; i < 3; ++i) {
    rate_filter_[i].configure(c.cutoff_hz, fs, order);
    gyro_filter_[i].configure(c.cutoff_hz, fs, order);
    motor_filter_[i].configure(c.cutoff_hz, fs, order);
  }
  config_ = c;
  motor_alpha_ =
      c.motor_time_constant_s > 0.0 ? 1.0 - std::exp(-1.0 / (fs * c.motor_time_constant_s)) : 1.0;
  reset();
  return true;
}

void MomentObserver::reset() {
  motor_moment_nm_.setZero();
  last_filtered_rate_.setZero();
  estimate_nm_.setZero();
  primed_ = false;
}

const Eigen::Vector3d& MomentObserver::update(const Eigen::Vector3d& rate,
                                              const Eigen::Vector3d& motor_moment_nm) {
  if (!enabled()) return estimate_nm_;
  if (!rate.allFinite() || !motor_moment_nm.allFinite()) return estimate_nm_;
  const Eigen::Vector3d& j = config_.inertia_kg_m2;
  const Eigen::Vector3d gyro = rate.cross(j.cwiseProduct(rate));
  if (!primed_) {
    // Start from rest in the filters: a zero estimate, no derivative kick.
    motor_moment_nm_ = motor_moment_nm;
    for (int i = 0; i < 3; ++i) {
      rate_filter_[i].reset(rate[i]);
      gyro_filter_[i].reset(gyro[i]);
      motor_filter_[i].reset(motor_moment_nm[i]);
    }
    last_filtered_rate_ = rate;
    primed_ = true;
    return estimate_nm_;
  }
  motor_moment_nm_ += motor_alpha_ * (motor_moment_nm - motor_moment_nm_);
  const double fs = config_.sample_rate_hz;
  for (int i = 0; i < 3; ++i) {
    const double w = rate_filter_[i].apply(rate[i]);
    const double d = j[i] * (w - last_filtered_rate_[i]) * fs + gyro_filter_[i].apply(gyro[i]) -
                     motor_filter_[i].apply(motor_moment_nm_[i]);
    last_filtered_rate_[i] = w;
    estimate_nm_[i] = std::clamp(d, -config_.limit_nm[i], config_.limit_nm[i]);
  }
  return estimate_nm_;
}

}  // namespace apflight::rate_control
