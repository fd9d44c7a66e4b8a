// SPDX-License-Identifier: BSD-3-Clause
#include "hf_mpc/hf_mpc.hpp"

#include <cmath>

#include "model_flatness/model_flatness.hpp"
#include "validation/checks.hpp"

namespace apflight::hf_mpc {

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

Mat3 skew(const Vec3& w) {
  Mat3 m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

using validation::non_negative;

}  // namespace

bool valid(const HfMpcParams& p) {
  return std::isfinite(p.mass_kg) && p.mass_kg > 0.0 && std::isfinite(p.gravity_mps2) &&
         non_negative(p.q_position) && non_negative(p.q_velocity) && non_negative(p.q_attitude) &&
         p.r_rate.allFinite() && (p.r_rate.array() > 0.0).all() && std::isfinite(p.r_thrust) &&
         p.r_thrust > 0.0 && p.rate_max_radps.allFinite() &&
         (p.rate_max_radps.array() > 0.0).all() && std::isfinite(p.thrust_acc_max_mps2) &&
         p.thrust_acc_max_mps2 > 0.0 && std::isfinite(p.horizon_s) && p.horizon_s > 0.0 &&
         p.num_stages >= 2 && p.num_stages <= kMaxStages;
}

HfMpc::HfMpc(const aero::AeroModel& model, const HfMpcParams& params,
             const flatness::FlatnessConfig& flat_cfg)
    : model_(model), p_(params), flat_cfg_(flat_cfg) {
  params_ok_ = valid(p_);
  n_ = params_ok_ ? p_.num_stages : 2;
  dt_ = params_ok_ ? p_.horizon_s / n_ : 0.05;
}

void HfMpc::set_reference(int k, const FlatSample& s) {
  if (k < 0 || k > n_) return;
  samples_[k] = s;
  sample_set_[k] = s.position_m.allFinite() && s.velocity_mps.allFinite() &&
                   s.acceleration_mps2.allFinite() && s.jerk_mps3.allFinite();
}

void HfMpc::build_reference() {
  // alpha continuity along the horizon and from cycle to cycle (window: one branch of the lift
  // curve); after a reset the first stage searches the whole range around the phi-model alpha.
  constexpr double kWindowRad = 20.0 * M_PI / 180.0;
  double guess = alpha_guess_;
  for (int k = 0; k <= n_; ++k) {
    const FlatSample& s = samples_[k];
    const flatness::FlatState<double> fs =
        flatness::forward<double>(s.velocity_mps, s.acceleration_mps2, s.jerk_mps3, flat_cfg_);
    const bool wide = k == 0 && !has_alpha_;
    const model_flatness::ModelAttitude m = model_flatness::attitude(
        model_, p_.mass_kg, fs, wide ? fs.alpha_rad : guess, wide ? M_PI / 2 : kWindowRad);
    R_ref_[k] = m.R_b;
    thrust_ref_[k] = m.thrust_acc_mps2;
    alpha_ref_[k] = m.alpha_rad;
    guess = m.alpha_rad;
  }
  alpha_guess_ = alpha_ref_[0];
  has_alpha_ = true;
  for (int k = 0; k < n_; ++k)
    omega_ref_[k] = model_flatness::rotation_log(R_ref_[k].transpose() * R_ref_[k + 1]) / dt_;
  omega_ref_[n_] = omega_ref_[n_ - 1];
}

void HfMpc::linearise(int k, Eigen::Matrix<double, kNx, kNx>* A, Eigen::Matrix<double, kNx, kNu>* B,
                      Eigen::Matrix<double, kNx, 1>* c) const {
  const Mat3& R = R_ref_[k];
  const Vec3 v_b = R.transpose() * samples_[k].velocity_mps;
  const Vec3 f = model_.wrench(v_b).force_b_n / p_.mass_kg;
  // df_a/dv_B by central differences (the models are piecewise smooth in v_B).
  constexpr double kH = 0.05;
  Mat3 J;
  for (int i = 0; i < 3; ++i) {
    const Vec3 h = kH * Vec3::Unit(i);
    J.col(i) = (model_.wrench(v_b + h).force_b_n - model_.wrench(v_b - h).force_b_n) /
               (2.0 * kH * p_.mass_kg);
  }
  const Vec3 b = thrust_ref_[k] * Vec3::UnitX() + f;
  Eigen::Matrix<double, kNx, kNx> Ac = Eigen::Matrix<double, kNx, kNx>::Zero();
  Eigen::Matrix<double, kNx, kNu> Bc = Eigen::Matrix<double, kNx, kNu>::Zero();
  Eigen::Matrix<double, kNx, 1> cc = Eigen::Matrix<double, kNx, 1>::Zero();
  Ac.block<3, 3>(0, 3).setIdentity();
  // v_B = Exp(-dtheta) R_r^T (v_r + dv) ~= v_B,r + [v_B,r]x dtheta + R_r^T dv.
  Ac.block<3, 3>(3, 3) = R * J * R.transpose();
  Ac.block<3, 3>(3, 6) = -R * skew(b) + R * J * skew(v_b);
  Ac.block<3, 3>(6, 6) = -skew(omega_ref_[k]);
  Bc.block<3, 1>(3, 3) = R.col(0);
  Bc.block<3, 3>(6, 0).setIdentity();
  cc.segment<3>(3) = Vec3(0.0, 0.0, p_.gravity_mps2) + R * b - samples_[k].acceleration_mps2;
  const Eigen::Matrix<double, kNx, kNx> I = Eigen::Matrix<double, kNx, kNx>::Identity();
  const Eigen::Matrix<double, kNx, kNx> Phi = I * dt_ + Ac * (0.5 * dt_ * dt_);
  *A = I + Ac * dt_ + Ac * Ac * (0.5 * dt_ * dt_);
  *B = Phi * Bc;
  *c = Phi * cc;
}

HfMpcStatus HfMpc::solve(const HfMpcState& state, HfMpcOutput* out) {
  *out = HfMpcOutput{};
  if (!params_ok_) return out->status = HfMpcStatus::kInvalidParams;
  const Eigen::Quaterniond q = state.attitude.normalized();
  bool refs_ok = true;
  for (int k = 0; k <= n_; ++k) refs_ok = refs_ok && sample_set_[k];
  if (!refs_ok || !state.position_m.allFinite() || !state.velocity_mps.allFinite() ||
      !q.coeffs().allFinite()) {
    out->thrust_acc_mps2 = p_.gravity_mps2;
    return out->status = HfMpcStatus::kInvalidInput;
  }
  build_reference();

  qp_.clear(n_);
  qp_.x0.segment<3>(0) = state.position_m - samples_[0].position_m;
  qp_.x0.segment<3>(3) = state.velocity_mps - samples_[0].velocity_mps;
  qp_.x0.segment<3>(6) = model_flatness::rotation_log(R_ref_[0].transpose() * q.toRotationMatrix());
  Eigen::Matrix<double, kNx, 1> qd;
  qd << p_.q_position, p_.q_velocity, p_.q_attitude;
  Eigen::Matrix<double, kNu, 1> rd;
  rd << p_.r_rate, p_.r_thrust;
  for (int k = 0; k < n_; ++k) {
    linearise(k, &qp_.A[k], &qp_.B[k], &qp_.b[k]);
    qp_.R[k] = rd.asDiagonal();
    qp_.lbu[k] << -p_.rate_max_radps - omega_ref_[k], -thrust_ref_[k];
    qp_.ubu[k] << p_.rate_max_radps - omega_ref_[k], p_.thrust_acc_max_mps2 - thrust_ref_[k];
  }
  for (int k = 1; k <= n_; ++k) qp_.Q[k] = qd.asDiagonal();

  qp::IpmSettings settings = p_.qp;
  settings.warm_start = false;
  qp::IpmInfo info;
  const qp::QpStatus qs = solver_.solve(qp_, sol_, settings, &info);
  out->qp_iterations = info.iterations;
  out->attitude_ref = R_ref_[0];
  out->alpha_ref_rad = alpha_ref_[0];
  HfMpcStatus st = HfMpcStatus::kOk;
  if (qs == qp::QpStatus::kMaxIterations || qs == qp::QpStatus::kTimeBudget) {
    st = HfMpcStatus::kQpMaxIterations;
  } else if (qs != qp::QpStatus::kSuccess) {
    st = HfMpcStatus::kQpFailed;
  }
  const Eigen::Matrix<double, kNu, 1>& u0 = sol_.u[0];
  if (usable(st) && u0.allFinite()) {
    out->body_rate_radps = omega_ref_[0] + u0.head<3>();
    out->thrust_acc_mps2 = thrust_ref_[0] + u0[3];
  } else {
    if (usable(st)) st = HfMpcStatus::kQpFailed;
    out->thrust_acc_mps2 = p_.gravity_mps2;
  }
  return out->status = st;
}

}  // namespace apflight::hf_mpc
