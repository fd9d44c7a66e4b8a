// SPDX-License-Identifier: BSD-3-Clause
#include "linear_transition/linear_transition.hpp"

#include <algorithm>
#include <cmath>

#include "model_flatness/model_flatness.hpp"

namespace apflight::linear_transition {

bool valid(const LinearTransitionParams& p) {
  const double v[] = {p.level_pitch_rad,     p.kp_per_s2,           p.kd_per_s,
                      p.ki_per_s3,           p.integral_limit_mps2, p.sin_pitch_min,
                      p.thrust_acc_max_mps2, p.gravity_mps2,        p.pitch_per_height_rad_per_m,
                      p.pitch_trim_max_rad};
  for (double x : v)
    if (!std::isfinite(x) || x < 0.0) return false;
  return p.sin_pitch_min > 0.0 && p.k_att_per_s.allFinite() && p.rate_max_radps.allFinite() &&
         (p.k_att_per_s.array() > 0.0).all() && (p.rate_max_radps.array() > 0.0).all();
}

double pitch_reference(const TransitionSchedule& s, const LinearTransitionParams& p, double t_s) {
  const auto ramp = [](double t, double t0, double t1, double a, double b) {
    if (t1 <= t0) return t < t0 ? a : b;
    const double x = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
    return a + (b - a) * x;
  };
  const double hover = M_PI / 2;
  if (t_s < s.backward_start_s)
    return ramp(t_s, s.forward_start_s, s.forward_end_s, hover, p.level_pitch_rad);
  return ramp(t_s, s.backward_start_s, s.backward_end_s, p.level_pitch_rad, hover);
}

Eigen::Matrix3d attitude_of(double pitch_rad, double heading_rad) {
  const Eigen::Vector3d h(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  const Eigen::Vector3d up(0.0, 0.0, -1.0);
  Eigen::Matrix3d R;
  R.col(0) = std::cos(pitch_rad) * h + std::sin(pitch_rad) * up;
  R.col(1) = Eigen::Vector3d(-std::sin(heading_rad), std::cos(heading_rad), 0.0);
  R.col(2) = R.col(0).cross(R.col(1));
  return R;
}

LinearTransitionOutput LinearTransition::update(const TransitionSchedule& s, double t_s,
                                                const Eigen::Vector3d& position_m,
                                                const Eigen::Vector3d& velocity_mps,
                                                const Eigen::Quaterniond& attitude,
                                                double ref_down_m, double ref_down_rate_mps,
                                                double dt_s) {
  LinearTransitionOutput out;
  const Eigen::Quaterniond q = attitude.normalized();
  if (!position_m.allFinite() || !velocity_mps.allFinite() || !q.coeffs().allFinite() ||
      !std::isfinite(t_s) || !std::isfinite(ref_down_m) || !std::isfinite(ref_down_rate_mps) ||
      !(dt_s >= 0.0)) {
    out.thrust_acc_mps2 = p_.gravity_mps2;
    return out;
  }
  constexpr double kFeedForwardDt = 0.02;
  // Height error e (up positive: ref_down - p_down) also trims the pitch: a wing at a fixed pitch
  // carries more lift than weight above its trim speed, which thrust alone (down to zero) cannot
  // cancel. Too high: pitch up, which bleeds speed and with it lift (pitching down would speed
  // the wing up and climb faster).
  const double e = ref_down_m - position_m.z(), e_rate = ref_down_rate_mps - velocity_mps.z();
  const double trim =
      std::clamp(p_.pitch_per_height_rad_per_m * e, -p_.pitch_trim_max_rad, p_.pitch_trim_max_rad);
  const double th0 = pitch_reference(s, p_, t_s) + trim,
               th1 = pitch_reference(s, p_, t_s + kFeedForwardDt) + trim;
  const Eigen::Matrix3d R_des = attitude_of(th0, s.heading_rad);
  const Eigen::Vector3d omega_ff =
      model_flatness::rotation_log(R_des.transpose() * attitude_of(th1, s.heading_rad)) /
      kFeedForwardDt;
  const Eigen::Matrix3d R = q.toRotationMatrix();
  out.body_rate_radps =
      model_flatness::attitude_rate_command(R, R_des, omega_ff, p_.k_att_per_s, p_.rate_max_radps);
  // Altitude hold through the thrust along the (measured) thrust axis.
  integral_ += e * std::min(dt_s, 0.1);
  if (p_.ki_per_s3 > 0.0) {
    const double lim = p_.integral_limit_mps2 / p_.ki_per_s3;
    integral_ = std::clamp(integral_, -lim, lim);
  }
  const double a_down = p_.kp_per_s2 * e + p_.kd_per_s * e_rate + p_.ki_per_s3 * integral_;
  const double sin_pitch = std::max(-R(2, 0), p_.sin_pitch_min);  // x_b . up
  out.thrust_acc_mps2 =
      std::clamp((p_.gravity_mps2 - a_down) / sin_pitch, 0.0, p_.thrust_acc_max_mps2);
  out.pitch_ref_rad = th0;
  out.valid = out.body_rate_radps.allFinite() && std::isfinite(out.thrust_acc_mps2);
  return out;
}

}  // namespace apflight::linear_transition
