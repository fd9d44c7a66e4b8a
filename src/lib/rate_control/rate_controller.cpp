// SPDX-License-Identifier: BSD-3-Clause
#include "rate_control/rate_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "validation/checks.hpp"

namespace apflight::rate_control {
namespace {

using validation::non_negative;

bool filter_ok(double cutoff_hz, double sample_hz, int order) {
  LowPassFilter probe;
  return probe.configure(cutoff_hz, sample_hz, order);
}

}  // namespace

double integral_tail_prefilter_gain(double kp, double ki, double kd, double motor_tau_s) {
  if (!(kp > 0.0) || !(ki > 0.0) || !(motor_tau_s >= 0.0) ||
      !std::isfinite(kd + ki + kp + motor_tau_s)) {
    return 1.0;
  }
  // g(p) = -tau p^3 + (1 + kd) p^2 - kp p + ki, g(0) = ki > 0; Newton from the small-ki estimate.
  double p = ki / kp;
  for (int it = 0; it < 50; ++it) {
    const double g = ((-motor_tau_s * p + (1.0 + kd)) * p - kp) * p + ki;
    const double dg = (-3.0 * motor_tau_s * p + 2.0 * (1.0 + kd)) * p - kp;
    if (!(std::abs(dg) > 0.0)) return 1.0;
    const double step = g / dg;
    p -= step;
    if (std::abs(step) < 1e-13 * (1.0 + p)) break;
  }
  const double residual = ((-motor_tau_s * p + (1.0 + kd)) * p - kp) * p + ki;
  if (!(p > 0.0) || !(std::abs(residual) < 1e-9 * (ki + kp))) return 1.0;
  return std::clamp(ki / (kp * p), 0.0, 1.0);
}

bool RateController::configure(const RateControlConfig& config) {
  const double fs = config.sample_rate_hz;
  if (!std::isfinite(fs) || fs <= 0.0) return false;
  if (!non_negative(config.kp_per_s) || !non_negative(config.ki_per_s2) ||
      !non_negative(config.kd) || !non_negative(config.integrator_limit_rad_s2) ||
      !non_negative(config.max_angular_accel_rad_s2)) {
    return false;
  }
  if (!std::isfinite(config.motor_time_constant_s) || config.motor_time_constant_s < 0.0)
    return false;
  if (!config.inertia_kg_m2.allFinite() || (config.inertia_kg_m2.array() <= 0.0).any())
    return false;
  if (!filter_ok(config.derivative_cutoff_hz, fs, config.derivative_filter_order) ||
      !filter_ok(config.output_cutoff_hz, fs, config.output_filter_order)) {
    return false;
  }
  config_ = config;
  for (int i = 0; i < 3; ++i) {
    const double gain =
        config.cancel_integral_tail
            ? integral_tail_prefilter_gain(config.kp_per_s[i], config.ki_per_s2[i], config.kd[i],
                                           config.motor_time_constant_s)
            : 1.0;
    prefilter_gain_[i] = gain;
    const double lag_hz =
        gain < 1.0 ? config.ki_per_s2[i] / config.kp_per_s[i] / (2.0 * std::numbers::pi) : 0.0;
    if (!setpoint_lag_[i].configure(lag_hz, fs, gain < 1.0 ? 1 : 0)) {
      prefilter_gain_[i] = 1.0;  // corner above Nyquist: no tail worth cancelling
      setpoint_lag_[i].configure(0.0, fs, 0);
    }
    pid_[i].configure(
        {config.kp_per_s[i], config.ki_per_s2[i], config.kd[i], config.integrator_limit_rad_s2[i]},
        fs, config.derivative_cutoff_hz, config.derivative_filter_order);
    output_filter_[i].configure(config.output_cutoff_hz, fs, config.output_filter_order);
  }
  reset();
  return true;
}

void RateController::reset() {
  for (int i = 0; i < 3; ++i) {
    pid_[i].reset();
    output_filter_[i].reset(0.0);
    setpoint_lag_[i].reset(0.0);
  }
  prefilter_primed_ = false;
  last_good_rate_.setZero();
}

Eigen::Vector3d RateController::integrator() const {
  return {pid_[0].integrator(), pid_[1].integrator(), pid_[2].integrator()};
}

RateControlOutput RateController::update(const RateControlInput& in) {
  RateControlOutput out;
  Eigen::Vector3d rate;
  Eigen::Vector3d alpha_sp;
  for (int i = 0; i < 3; ++i) {
    double sp = in.rate_sp_rad_s[i];
    if (!std::isfinite(sp)) {
      sp = 0.0;
      out.input_invalid = true;
    }
    if (std::isfinite(in.rate_rad_s[i])) {
      last_good_rate_[i] = in.rate_rad_s[i];
    } else {
      out.input_invalid = true;
    }
    rate[i] = last_good_rate_[i];
    double ff = in.angular_accel_ff_rad_s2[i];
    if (!std::isfinite(ff)) {
      ff = 0.0;
      out.input_invalid = true;
    }
    if (!prefilter_primed_) setpoint_lag_[i].reset(sp);  // start without a transient
    const double b = prefilter_gain_[i];
    const double shaped = b * sp + (1.0 - b) * setpoint_lag_[i].apply(sp);
    const int axis = mixer::kMomentX + i;
    const double u =
        pid_[i].update(shaped, rate[i], in.saturation.upper[axis], in.saturation.lower[axis]);
    const double limit = config_.max_angular_accel_rad_s2[i];
    alpha_sp[i] =
        std::clamp(output_filter_[i].apply(std::clamp(u + ff, -limit, limit)), -limit, limit);
  }
  prefilter_primed_ = true;
  const Eigen::Vector3d& j = config_.inertia_kg_m2;
  Eigen::Vector3d moment = j.cwiseProduct(alpha_sp);
  if (config_.gyroscopic_feedforward) moment += rate.cross(j.cwiseProduct(rate));
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(in.external_moment_nm[i])) {
      moment[i] -= in.external_moment_nm[i];
    } else {
      out.input_invalid = true;
    }
  }
  if (!moment.allFinite() || !alpha_sp.allFinite()) {
    // Unreachable with finite configuration; kept so that no NaN can ever leave the loop.
    reset();
    out.reset = true;
    moment.setZero();
    alpha_sp.setZero();
  }
  out.moment_nm = moment;
  out.angular_accel_sp_rad_s2 = alpha_sp;
  return out;
}

}  // namespace apflight::rate_control
