// SPDX-License-Identifier: BSD-3-Clause
#include "rate_control/thrust_controller.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::rate_control {

bool ThrustController::configure(const ThrustControlConfig& c) {
  const double values[] = {c.sample_rate_hz, c.mass_kg,      c.kp,
                           c.ki_per_s,       c.kd_s,         c.integrator_limit_mps2,
                           c.min_thrust_n,   c.max_thrust_n, c.default_thrust_accel_mps2};
  for (double v : values)
    if (!std::isfinite(v)) return false;
  if (c.sample_rate_hz <= 0.0 || c.mass_kg <= 0.0 || c.kp < 0.0 || c.ki_per_s < 0.0 ||
      c.kd_s < 0.0 || c.integrator_limit_mps2 < 0.0 || c.min_thrust_n < 0.0 ||
      c.max_thrust_n <= c.min_thrust_n) {
    return false;
  }
  LowPassFilter accel;
  if (!accel.configure(c.accel_cutoff_hz, c.sample_rate_hz, c.accel_filter_order)) return false;
  LowPassFilter deriv;
  if (c.kd_s > 0.0 && !deriv.configure(c.derivative_cutoff_hz, c.sample_rate_hz, 1)) return false;
  config_ = c;
  accel_filter_ = accel;
  pid_.configure({c.kp, c.ki_per_s, c.kd_s, c.integrator_limit_mps2}, c.sample_rate_hz,
                 c.derivative_cutoff_hz, c.kd_s > 0.0 ? 1 : 0);
  last_command_mps2_ = c.default_thrust_accel_mps2;
  reset(c.default_thrust_accel_mps2);
  return true;
}

void ThrustController::reset(double specific_force_x_mps2) {
  accel_filter_.reset(std::isfinite(specific_force_x_mps2) ? specific_force_x_mps2
                                                           : config_.default_thrust_accel_mps2);
  pid_.reset();
  clamped_high_ = false;
  clamped_low_ = false;
}

ThrustControlOutput ThrustController::update(const ThrustControlInput& in) {
  ThrustControlOutput out;
  if (std::isfinite(in.thrust_accel_sp_mps2)) {
    last_command_mps2_ = std::clamp(in.thrust_accel_sp_mps2, config_.min_thrust_n / config_.mass_kg,
                                    config_.max_thrust_n / config_.mass_kg);
  } else {
    out.input_invalid = true;
  }
  const double sp = last_command_mps2_;
  double correction = 0.0;
  if (std::isfinite(in.specific_force_x_mps2) &&
      std::abs(in.specific_force_x_mps2) <= config_.max_specific_force_mps2) {
    const double measured = accel_filter_.apply(in.specific_force_x_mps2);
    correction = pid_.update(sp, measured, in.saturation.upper[mixer::kThrust] || clamped_high_,
                             in.saturation.lower[mixer::kThrust] || clamped_low_);
  } else {
    out.input_invalid = true;
    correction = pid_.integrator();
  }
  out.filtered_specific_force_x_mps2 = accel_filter_.output();
  const double thrust = config_.mass_kg * (sp + correction);
  clamped_high_ = !(thrust <= config_.max_thrust_n);
  clamped_low_ = thrust < config_.min_thrust_n;
  out.thrust_n = std::isfinite(thrust)
                     ? std::clamp(thrust, config_.min_thrust_n, config_.max_thrust_n)
                     : std::clamp(config_.mass_kg * config_.default_thrust_accel_mps2,
                                  config_.min_thrust_n, config_.max_thrust_n);
  return out;
}

}  // namespace apflight::rate_control
