// SPDX-License-Identifier: BSD-3-Clause
#include "cascaded_pid/cascaded_pid.hpp"

#include <algorithm>
#include <cmath>

#include "model_flatness/model_flatness.hpp"
#include "validation/checks.hpp"

namespace apflight::cascaded_pid {

namespace {

// Search window of alpha around the previous cycle's solution: keeps alpha on its branch of the
// lift curve (alpha moves < 5 deg per 20 ms cycle at the pitch-rate bound).
constexpr double kAlphaWindowRad = 20.0 * M_PI / 180.0;

using validation::non_negative;

}  // namespace

bool valid(const CascadedPidParams& p) {
  return std::isfinite(p.mass_kg) && p.mass_kg > 0.0 && non_negative(p.kp_per_s2) &&
         non_negative(p.kd_per_s) && non_negative(p.ki_per_s3) &&
         std::isfinite(p.integral_limit_mps2) && p.integral_limit_mps2 >= 0.0 &&
         non_negative(p.k_att_per_s) && non_negative(p.rate_max_radps) &&
         std::isfinite(p.thrust_acc_max_mps2) && p.thrust_acc_max_mps2 > 0.0;
}

CascadedPid::CascadedPid(const aero::AeroModel& model, const CascadedPidParams& params,
                         const flatness::FlatnessConfig& flat_cfg)
    : model_(model), p_(params), flat_cfg_(flat_cfg) {}

void CascadedPid::reset() {
  integral_.setZero();
  has_alpha_ = false;
}

CascadedPidOutput CascadedPid::update(const VehicleState& state, const ReferenceSample& ref,
                                      const ReferenceSample& ref_next, double dt_ff_s,
                                      double dt_s) {
  CascadedPidOutput out;
  const Eigen::Quaterniond q = state.attitude.normalized();
  if (!state.position_m.allFinite() || !state.velocity_mps.allFinite() || !q.coeffs().allFinite() ||
      !ref.position_m.allFinite() || !ref.velocity_mps.allFinite() ||
      !ref.acceleration_mps2.allFinite() || !ref.jerk_mps3.allFinite() ||
      !ref_next.velocity_mps.allFinite() || !ref_next.acceleration_mps2.allFinite() ||
      !ref_next.jerk_mps3.allFinite() || !(dt_ff_s > 0.0) || !(dt_s >= 0.0)) {
    out.thrust_acc_mps2 = flat_cfg_.gravity_mps2;
    return out;
  }
  // Position loop with a clamped integrator (anti wind-up).
  const Eigen::Vector3d e_p = ref.position_m - state.position_m;
  const Eigen::Vector3d e_v = ref.velocity_mps - state.velocity_mps;
  integral_ += e_p * std::min(dt_s, 0.1);
  for (int i = 0; i < 3; ++i) {
    if (p_.ki_per_s3[i] > 0.0) {
      const double lim = p_.integral_limit_mps2 / p_.ki_per_s3[i];
      integral_[i] = std::clamp(integral_[i], -lim, lim);
    }
  }
  const Eigen::Vector3d a_des = ref.acceleration_mps2 + p_.kp_per_s2.cwiseProduct(e_p) +
                                p_.kd_per_s.cwiseProduct(e_v) +
                                p_.ki_per_s3.cwiseProduct(integral_);

  // Desired attitude: the stability frame of the reference velocity and the desired proper
  // acceleration, alpha from the true model. (The measured velocity would make the heading
  // follow the velocity noise at hover, where its direction means nothing.)
  const flatness::FlatState<double> fs =
      flatness::forward<double>(ref.velocity_mps, a_des, ref.jerk_mps3, flat_cfg_);
  const model_flatness::ModelAttitude md =
      has_alpha_ ? model_flatness::attitude(model_, p_.mass_kg, fs, alpha_prev_, kAlphaWindowRad)
                 : model_flatness::attitude(model_, p_.mass_kg, fs, fs.alpha_rad);
  alpha_prev_ = md.alpha_rad;

  // Feed-forward: the body rate of the reference attitude along the trajectory.
  const flatness::FlatState<double> f0 =
      flatness::forward<double>(ref.velocity_mps, ref.acceleration_mps2, ref.jerk_mps3, flat_cfg_);
  const flatness::FlatState<double> f1 = flatness::forward<double>(
      ref_next.velocity_mps, ref_next.acceleration_mps2, ref_next.jerk_mps3, flat_cfg_);
  const model_flatness::ModelAttitude r0 =
      has_alpha_
          ? model_flatness::attitude(model_, p_.mass_kg, f0, alpha_ref_prev_, kAlphaWindowRad)
          : model_flatness::attitude(model_, p_.mass_kg, f0, f0.alpha_rad);
  const model_flatness::ModelAttitude r1 =
      model_flatness::attitude(model_, p_.mass_kg, f1, r0.alpha_rad, kAlphaWindowRad);
  alpha_ref_prev_ = r0.alpha_rad;
  has_alpha_ = true;
  const Eigen::Vector3d omega_ff =
      model_flatness::rotation_log(r0.R_b.transpose() * r1.R_b) / dt_ff_s;
  const Eigen::Vector3d rate = model_flatness::attitude_rate_command(
      q.toRotationMatrix(), md.R_b, omega_ff, p_.k_att_per_s, p_.rate_max_radps);

  out.body_rate_radps = rate;
  out.thrust_acc_mps2 = std::clamp(md.thrust_acc_mps2, 0.0, p_.thrust_acc_max_mps2);
  out.attitude_sp = md.R_b;
  out.alpha_sp_rad = md.alpha_rad;
  out.alpha_root_found = md.root_found;
  out.valid = rate.allFinite() && std::isfinite(out.thrust_acc_mps2);
  if (!out.valid) {
    out.body_rate_radps.setZero();
    out.thrust_acc_mps2 = flat_cfg_.gravity_mps2;
  }
  return out;
}

}  // namespace apflight::cascaded_pid
