// SPDX-License-Identifier: BSD-3-Clause
#include "rate_control/hover_controller.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::rate_control {
namespace {

// v scaled down to norm max_norm when longer.
Eigen::Vector2d clamp_norm(const Eigen::Vector2d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector2d(v * (max_norm / n)) : v;
}

bool attitude_usable(const Eigen::Quaterniond& q) {
  return q.coeffs().allFinite() && q.norm() > 0.5 && q.norm() < 2.0;
}

}  // namespace

bool HoverController::configure(const HoverControlConfig& c) {
  const double scalars[] = {c.sample_rate_hz,
                            c.gravity_mps2,
                            c.altitude_gain_per_s,
                            c.vertical_speed_gain_per_s,
                            c.vertical_speed_ki_per_s2,
                            c.vertical_integrator_limit_mps2,
                            c.max_climb_speed_mps,
                            c.max_descent_speed_mps,
                            c.max_vertical_accel_mps2,
                            c.horizontal_damping_per_s,
                            c.horizontal_position_gain_per_s,
                            c.horizontal_speed_ki_per_s2,
                            c.horizontal_integrator_limit_mps2,
                            c.max_horizontal_speed_mps,
                            c.position_latch_speed_mps,
                            c.max_tilt_rad,
                            c.min_tilt_cos,
                            c.min_thrust_accel_mps2,
                            c.max_thrust_accel_mps2};
  for (double v : scalars)
    if (!std::isfinite(v) || v < 0.0) return false;
  if (c.sample_rate_hz <= 0.0 || c.max_tilt_rad >= 1.2 || c.min_tilt_cos <= 0.0 ||
      c.min_tilt_cos > 1.0 || c.max_thrust_accel_mps2 <= c.min_thrust_accel_mps2) {
    return false;
  }
  if (!c.attitude_gain_per_s.allFinite() || (c.attitude_gain_per_s.array() < 0.0).any() ||
      !c.max_rate_rad_s.allFinite() || (c.max_rate_rad_s.array() < 0.0).any()) {
    return false;
  }
  config_ = c;
  reset(Eigen::Quaterniond::Identity(), 0.0);
  return true;
}

void HoverController::reset(const Eigen::Quaterniond& attitude, double position_down_m) {
  vertical_integrator_mps2_ = 0.0;
  horizontal_integrator_mps2_.setZero();
  hold_ne_latched_ = false;
  thrust_clamped_high_ = thrust_clamped_low_ = tilt_saturated_ = false;
  if (std::isfinite(position_down_m)) hold_down_m_ = position_down_m;
  if (!attitude_usable(attitude)) return;  // keep the previous heading
  const Eigen::Matrix3d r = attitude.normalized().toRotationMatrix();
  const Eigen::Vector3d nose(r(0, 0), r(1, 0), 0.0);
  const Eigen::Vector3d belly(r(0, 2), r(1, 2), 0.0);
  const Eigen::Vector3d h = belly.norm() >= nose.norm() ? belly : nose;
  if (h.norm() > 1e-3) heading_ned_ = h.normalized();
}

Eigen::Vector2d HoverController::horizontal_demand(const HoverInput& in, double dt) {
  const HoverControlConfig& c = config_;
  const Eigen::Vector2d v = in.velocity_ned_mps.head<2>();
  if (!in.position_ne_m.allFinite()) {
    hold_ne_latched_ = false;
    horizontal_integrator_mps2_.setZero();
    return -c.horizontal_damping_per_s * v;
  }
  if (!hold_ne_latched_ && v.norm() <= c.position_latch_speed_mps) {
    hold_ne_m_ = in.position_ne_m;
    hold_ne_latched_ = true;
  }
  if (!hold_ne_latched_) return -c.horizontal_damping_per_s * v;
  if (in.near_ground) return horizontal_integrator_mps2_ - c.horizontal_damping_per_s * v;
  const Eigen::Vector2d v_sp =
      clamp_norm(c.horizontal_position_gain_per_s * (hold_ne_m_ - in.position_ne_m),
                 c.max_horizontal_speed_mps);
  const Eigen::Vector2d error = v_sp - v;
  if (!tilt_saturated_) {
    horizontal_integrator_mps2_ =
        clamp_norm(horizontal_integrator_mps2_ + c.horizontal_speed_ki_per_s2 * dt * error,
                   c.horizontal_integrator_limit_mps2);
  }
  return c.horizontal_damping_per_s * error + horizontal_integrator_mps2_;
}

HoverOutput HoverController::update(const HoverInput& in) {
  HoverOutput out;
  const HoverControlConfig& c = config_;
  const double dt = 1.0 / c.sample_rate_hz;

  if (in.mode != last_mode_) {
    // A new vertical task (climb done, descent begun): its own integrator; the horizontal hold
    // and its wind estimate carry on.
    vertical_integrator_mps2_ = 0.0;
    if (in.mode == VerticalMode::kHoldAltitude && std::isfinite(in.position_down_m))
      hold_down_m_ = in.position_down_m;
  }
  last_mode_ = in.mode;

  // Vertical and horizontal acceleration demand (NED).
  const bool kinematics_ok =
      in.velocity_ned_mps.allFinite() && std::isfinite(in.position_down_m) &&
      (in.mode == VerticalMode::kHoldAltitude || std::isfinite(in.vertical_speed_down_sp_mps));
  double accel_down = 0.0;
  Eigen::Vector2d accel_horizontal = Eigen::Vector2d::Zero();
  if (kinematics_ok) {
    const double v_sp = std::clamp(in.mode == VerticalMode::kHoldAltitude
                                       ? c.altitude_gain_per_s * (hold_down_m_ - in.position_down_m)
                                       : in.vertical_speed_down_sp_mps,
                                   -c.max_climb_speed_mps, c.max_descent_speed_mps);
    const double error = v_sp - in.velocity_ned_mps.z();
    // Integrate unless the thrust clamp already blocks that direction (more thrust = up = -down).
    const bool freeze =
        (thrust_clamped_high_ && error < 0.0) || (thrust_clamped_low_ && error > 0.0);
    if (!freeze) {
      vertical_integrator_mps2_ =
          std::clamp(vertical_integrator_mps2_ + c.vertical_speed_ki_per_s2 * error * dt,
                     -c.vertical_integrator_limit_mps2, c.vertical_integrator_limit_mps2);
    }
    accel_down = std::clamp(c.vertical_speed_gain_per_s * error + vertical_integrator_mps2_,
                            -c.max_vertical_accel_mps2, c.max_vertical_accel_mps2);
    accel_horizontal = horizontal_demand(in, dt);
  } else {
    out.vertical_invalid = true;
  }

  // Desired thrust direction: specific force a - g, horizontal part limited to max_tilt.
  const double up_force = std::max(c.gravity_mps2 - accel_down, c.min_thrust_accel_mps2);
  const double max_horizontal = std::tan(c.max_tilt_rad) * up_force;
  tilt_saturated_ = accel_horizontal.norm() > max_horizontal;
  accel_horizontal = clamp_norm(accel_horizontal, max_horizontal);
  const Eigen::Vector3d x_des =
      Eigen::Vector3d(accel_horizontal.x(), accel_horizontal.y(), -up_force).normalized();
  const Eigen::Vector3d z_des = (heading_ned_ - heading_ned_.dot(x_des) * x_des).normalized();
  const Eigen::Vector3d y_des = z_des.cross(x_des);
  Eigen::Matrix3d r_des;
  r_des << x_des, y_des, z_des;
  out.attitude_sp = Eigen::Quaterniond(r_des).normalized();

  double cos_tilt = 1.0;
  if (attitude_usable(in.attitude)) {
    const Eigen::Quaterniond q = in.attitude.normalized();
    cos_tilt = -(q * Eigen::Vector3d::UnitX()).z();  // x_b . up
    Eigen::Quaterniond q_err = q.conjugate() * out.attitude_sp;
    if (q_err.w() < 0.0) q_err.coeffs() = -q_err.coeffs();
    const Eigen::Vector3d rate = 2.0 * c.attitude_gain_per_s.cwiseProduct(q_err.vec());
    out.rate_sp_rad_s = rate.cwiseMax(-c.max_rate_rad_s).cwiseMin(c.max_rate_rad_s);
  } else {
    out.attitude_invalid = true;
  }

  const double thrust_accel = up_force / std::max(cos_tilt, c.min_tilt_cos);
  thrust_clamped_high_ = thrust_accel > c.max_thrust_accel_mps2;
  thrust_clamped_low_ = thrust_accel < c.min_thrust_accel_mps2;
  out.thrust_accel_sp_mps2 =
      std::clamp(thrust_accel, c.min_thrust_accel_mps2, c.max_thrust_accel_mps2);
  return out;
}

}  // namespace apflight::rate_control
