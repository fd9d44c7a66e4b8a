// SPDX-License-Identifier: BSD-3-Clause
#include "mpc/tailsitter_mpc.hpp"

#include <cmath>

#include "mpc/quaternion_chart.hpp"
#include "qp/ocp_qp_io.hpp"
#include "validation/checks.hpp"

namespace apflight::mpc {

namespace {

using validation::non_negative;
using validation::positive;

bool trajectory_finite(const std::array<StateVec, kMaxStages + 1>& x,
                       const std::array<InputVec, kMaxStages>& u, int n) {
  for (int k = 0; k < n; ++k) {
    if (!x[k].allFinite() || !u[k].allFinite()) return false;
  }
  return x[n].allFinite();
}

}  // namespace

bool valid(const MpcParams& p) {
  const MpcWeights& w = p.weights;
  const MpcLimits& l = p.limits;
  return valid(p.model) && positive(p.horizon_s) && p.num_stages >= 1 &&
         p.num_stages <= kMaxStages && p.rk4_substeps >= 1 && p.rk4_substeps <= 16 &&
         p.shift_stages >= 0 && p.shift_stages <= p.num_stages && non_negative(w.position) &&
         non_negative(w.velocity) && non_negative(w.lateral_axis) && positive(w.thrust_rate) &&
         positive(w.slack_linear) && positive(w.slack_quadratic) &&
         l.body_rate_max_radps.allFinite() && (l.body_rate_max_radps.array() > 0.0).all() &&
         std::isfinite(l.motor_thrust_min_n) && std::isfinite(l.motor_thrust_max_n) &&
         l.motor_thrust_min_n < l.motor_thrust_max_n && positive(l.thrust_rate_max_mps3) &&
         p.qp.max_iterations >= 1 && std::isfinite(p.control_period_s) && p.control_period_s >= 0.0;
}

const char* to_string(MpcStatus s) {
  switch (s) {
    case MpcStatus::kOk: return "ok";
    case MpcStatus::kQpMaxIterations: return "qp_max_iterations";
    case MpcStatus::kQpFailed: return "qp_failed";
    case MpcStatus::kNonFinite: return "non_finite";
    case MpcStatus::kInvalidState: return "invalid_state";
    case MpcStatus::kInvalidReference: return "invalid_reference";
    case MpcStatus::kInvalidParams: return "invalid_params";
    case MpcStatus::kNotInitialized: return "not_initialized";
  }
  return "unknown";
}

bool TailsitterMpc::configure(const MpcParams& params) {
  params_ = params;
  params_ok_ = valid(params);
  model_ = TailsitterModel(params.model);
  kappa_per_m_rad_ = params.model.cz_alpha_gain_per_m_rad;
  kappa_curve_ = KappaCurve{};
  reset();
  needs_shift_ = false;
  ref_set_.fill(false);
  last_qp_status_ = qp::QpStatus::kInvalidInput;
  last_qp_info_ = qp::IpmInfo{};
  n_ = params_ok_ ? params_.num_stages : 1;
  dt_ = params_ok_ ? params_.horizon_s / n_ : 0.0;
  const double m = params_.model.mass_kg;
  input_weight_ = params_ok_ ? params_.weights.thrust_rate / (m * m) : 0.0;
  thrust_rate_max_nps_ = params_ok_ ? params_.limits.thrust_rate_max_mps3 * m : 0.0;
  qp_.clear(n_);
  for (auto& x : x_) x.setZero();
  for (auto& u : u_) u.setZero();
  if (!params_ok_) return false;

  // Constant parts of the QP: input Hessian and the softness of the state bounds.
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n_; ++k) qp_.R[k] = input_weight_ * Qp::MatUU::Identity();
  for (int k = 1; k <= n_; ++k) {
    qp_.lbx[k].setConstant(-inf);
    qp_.ubx[k].setConstant(inf);
    for (int i = eidx::kRate; i < eidx::kRate + 3; ++i) qp_.soft_x[k](i) = true;
    for (int i = eidx::kThrust; i < eidx::kThrust + 4; ++i) qp_.soft_x[k](i) = true;
    for (int i = 0; i < kNe; ++i) {
      if (!qp_.soft_x[k](i)) continue;
      qp_.zl[k](i) = qp_.zu[k](i) = params_.weights.slack_linear;
      qp_.Zl[k](i) = qp_.Zu[k](i) = params_.weights.slack_quadratic;
    }
  }
  return true;
}

MpcStatus TailsitterMpc::set_reference(int k, const Eigen::Vector3d& p_ref_m,
                                       const Eigen::Vector3d& v_ref_mps,
                                       const Eigen::Vector3d& yb_ref) {
  if (!params_ok_) return MpcStatus::kInvalidParams;
  if (k < 0 || k > n_) return MpcStatus::kInvalidReference;
  const double yb_norm = yb_ref.norm();
  if (!p_ref_m.allFinite() || !v_ref_mps.allFinite() || !std::isfinite(yb_norm) || yb_norm < 0.5 ||
      yb_norm > 2.0) {
    ref_set_[k] = false;
    prepared_ = false;  // the QP built from the old reference must not be used silently
    return MpcStatus::kInvalidReference;
  }
  p_ref_[k] = p_ref_m;
  v_ref_[k] = v_ref_mps;
  yb_ref_[k] = yb_ref / yb_norm;
  ref_set_[k] = true;
  return MpcStatus::kOk;
}

StateVec TailsitterMpc::to_augmented(const MpcState& m, const Eigen::Vector4d& thrust) const {
  StateVec s;
  const Eigen::Quaterniond q = m.attitude.normalized();
  s << m.position_m, m.velocity_mps, q.w(), q.x(), q.y(), q.z(), m.body_rate_radps, m.cz_per_m,
      thrust;
  return s;
}

namespace {
bool state_ok(const MpcState& m) {
  const double qn = m.attitude.coeffs().norm();
  return m.position_m.allFinite() && m.velocity_mps.allFinite() && std::isfinite(qn) && qn > 0.5 &&
         qn < 2.0 && m.body_rate_radps.allFinite() && std::isfinite(m.cz_per_m);
}
}  // namespace

MpcStatus TailsitterMpc::initialize(const MpcState& state, const Eigen::Vector4d& motor_thrust_n) {
  if (!params_ok_) return MpcStatus::kInvalidParams;
  if (!state_ok(state) || !motor_thrust_n.allFinite()) return MpcStatus::kInvalidState;
  x_[0] = to_augmented(state, motor_thrust_n);
  model_.set_cz_alpha_gain(kappa_per_m_rad_);
  for (int k = 0; k < n_; ++k) {
    u_[k].setZero();
    x_[k + 1] = model_.step(x_[k], u_[k], dt_, params_.rk4_substeps);
  }
  if (!trajectory_finite(x_, u_, n_)) return MpcStatus::kNonFinite;
  // The previous multipliers belong to a discarded solution: from a fresh rollout a cold start
  // converges faster (8 vs 9-10 iterations in SITL take-off, where this runs every cycle).
  solver_.clear_dual_warm_start();
  initialized_ = true;
  prepared_ = false;
  needs_shift_ = false;
  return MpcStatus::kOk;
}

void TailsitterMpc::shift() {
  const int s = params_.shift_stages;
  if (s == 0) return;
  solver_.shift_dual_warm_start(s);
  const InputVec u_last = u_[n_ - 1];
  for (int k = 0; k + s <= n_; ++k) x_[k] = x_[k + s];
  for (int k = 0; k + s < n_; ++k) u_[k] = u_[k + s];
  for (int k = n_ - s; k < n_; ++k) {
    u_[k] = u_last;
    x_[k + 1] = model_.step(x_[k], u_[k], dt_, params_.rk4_substeps);
  }
}

void TailsitterMpc::build_costs_and_bounds() {
  const MpcWeights& w = params_.weights;
  const MpcLimits& l = params_.limits;
  const Eigen::Matrix3d yb_of_rotation =
      -skew(Eigen::Vector3d::UnitY());  // d y_b = R (this) dtheta
  // Stage 0 carries no state cost (its state is fixed by the measurement).
  qp_.Q[0].setZero();
  qp_.q[0].setZero();
  for (int k = 1; k <= n_; ++k) {
    const StateVec& x = x_[k];
    Qp::MatXX& Q = qp_.Q[k];
    Qp::VecX& q = qp_.q[k];
    // Gauss-Newton: residual r(x (+) dx) ~= r + J dx, Hessian J' W J, gradient J' W r.
    Q.diagonal().segment<3>(eidx::kPos) = w.position;
    Q.diagonal().segment<3>(eidx::kVel) = w.velocity;
    q.segment<3>(eidx::kPos) = w.position.cwiseProduct(x.segment<3>(sidx::kPos) - p_ref_[k]);
    q.segment<3>(eidx::kVel) = w.velocity.cwiseProduct(x.segment<3>(sidx::kVel) - v_ref_[k]);
    const Eigen::Matrix3d R = attitude(x).toRotationMatrix();
    const Eigen::Matrix3d J = R * yb_of_rotation;
    const Eigen::Vector3d r_yb = R.col(1) - yb_ref_[k];
    Q.block<3, 3>(eidx::kAtt, eidx::kAtt).noalias() =
        J.transpose() * w.lateral_axis.asDiagonal() * J;
    q.segment<3>(eidx::kAtt).noalias() = J.transpose() * w.lateral_axis.cwiseProduct(r_yb);

    // Bounds on the step: bound - linearisation point.
    qp_.lbx[k].segment<3>(eidx::kRate) = -l.body_rate_max_radps - x.segment<3>(sidx::kRate);
    qp_.ubx[k].segment<3>(eidx::kRate) = l.body_rate_max_radps - x.segment<3>(sidx::kRate);
    qp_.lbx[k].segment<4>(eidx::kThrust) =
        Eigen::Vector4d::Constant(l.motor_thrust_min_n) - x.segment<4>(sidx::kThrust);
    qp_.ubx[k].segment<4>(eidx::kThrust) =
        Eigen::Vector4d::Constant(l.motor_thrust_max_n) - x.segment<4>(sidx::kThrust);
  }
  for (int k = 0; k < n_; ++k) {
    qp_.r[k] = input_weight_ * u_[k];
    qp_.lbu[k] = Eigen::Vector4d::Constant(-thrust_rate_max_nps_) - u_[k];
    qp_.ubu[k] = Eigen::Vector4d::Constant(thrust_rate_max_nps_) - u_[k];
  }
}

// The stage's kappa is frozen at its linearisation point (as the reference is): the QP sees the
// curve's slope where the previous solution predicts alpha, not the curve's curvature.
double TailsitterMpc::kappa_of_stage(const StateVec& x) const {
  constexpr double kMinAirspeed_mps = 1.0;  // below, alpha is the direction of noise
  const Eigen::Vector3d v_b = attitude(x).conjugate() * (x.segment<3>(sidx::kVel) - model_.wind());
  if (!(v_b.squaredNorm() > kMinAirspeed_mps * kMinAirspeed_mps)) return kappa_per_m_rad_;
  return kappa_at(kappa_curve_, std::atan2(v_b.z(), v_b.x()), kappa_per_m_rad_);
}

MpcStatus TailsitterMpc::prepare() {
  if (!params_ok_) return MpcStatus::kInvalidParams;
  if (!initialized_) return MpcStatus::kNotInitialized;
  prepared_ = false;
  for (int k = 1; k <= n_; ++k) {
    if (!ref_set_[k]) return MpcStatus::kInvalidReference;
  }
  if (needs_shift_) {
    shift();
    needs_shift_ = false;
  }
  for (int k = 0; k < n_; ++k) {
    // Stage 0 starts at the measured state (feedback), whose alpha the caller's kappa is for.
    stage_kappa_[static_cast<std::size_t>(k)] = k == 0 ? kappa_per_m_rad_ : kappa_of_stage(x_[k]);
    model_.set_cz_alpha_gain(stage_kappa_[static_cast<std::size_t>(k)]);
    model_.linearize(x_[k], u_[k], x_[k + 1], dt_, params_.rk4_substeps, &qp_.A[k], &qp_.B[k],
                     &qp_.b[k]);
    if (!qp_.A[k].allFinite() || !qp_.B[k].allFinite() || !qp_.b[k].allFinite()) {
      return MpcStatus::kNonFinite;
    }
  }
  build_costs_and_bounds();
  prepared_ = true;
  return MpcStatus::kOk;
}

MpcStatus TailsitterMpc::feedback(const MpcState& measured, MpcOutput* out) {
  MpcStatus status = MpcStatus::kOk;
  if (!params_ok_) {
    status = MpcStatus::kInvalidParams;
  } else if (!state_ok(measured)) {
    status = MpcStatus::kInvalidState;
  } else if (!initialized_) {
    const double hover_n = params_.model.mass_kg * params_.model.gravity_mps2 / 4.0;
    status = initialize(measured, Eigen::Vector4d::Constant(hover_n));
  }
  if (status == MpcStatus::kOk && !prepared_) status = prepare();
  if (status != MpcStatus::kOk) {
    // Time moves on: the next prepare shifts, and a QP prepared before this call is stale.
    prepared_ = false;
    if (initialized_) needs_shift_ = true;
    fill_output(status, out);
    return status;
  }
  prepared_ = false;
  needs_shift_ = true;  // time moves on whether or not this step succeeds

  // Initial value: measured (p, v, q, Omega, c_z), f_c from the previous solution.
  Eigen::Vector4d fc0 = x_[0].segment<4>(sidx::kThrust);
  if (params_.shift_stages == 0 && params_.control_period_s > 0.0) {
    fc0 += u_[0] * std::min(params_.control_period_s, dt_);
    fc0 =
        fc0.cwiseMax(params_.limits.motor_thrust_min_n).cwiseMin(params_.limits.motor_thrust_max_n);
  }
  const StateVec x0 = to_augmented(measured, fc0);
  qp_.x0 = boxminus(x0, x_[0]);
  if (params_.qp.warm_start) {
    // The zero step is the shifted previous solution.
    for (int k = 0; k <= n_; ++k) {
      qp_sol_.x[k].setZero();
      qp_sol_.sl[k].setZero();
      qp_sol_.su[k].setZero();
      if (k < n_) qp_sol_.u[k].setZero();
    }
    qp_sol_.x[0] = qp_.x0;
  }
  last_qp_info_ = qp::IpmInfo{};
  last_qp_status_ = solver_.solve(qp_, qp_sol_, params_.qp, &last_qp_info_);
  const bool qp_usable = last_qp_status_ == qp::QpStatus::kSuccess ||
                         last_qp_status_ == qp::QpStatus::kMaxIterations ||
                         last_qp_status_ == qp::QpStatus::kTimeBudget;
  if (!qp_usable) {
    fill_output(MpcStatus::kQpFailed, out);
    return MpcStatus::kQpFailed;
  }

  // Full SQP step, committed only if everything is finite.
  std::array<StateVec, kMaxStages + 1>& x_new = x_candidate_;
  std::array<InputVec, kMaxStages>& u_new = u_candidate_;
  for (int k = 0; k <= n_; ++k) {
    x_new[k] = boxplus(x_[k], qp_sol_.x[k]);
    if (k < n_) u_new[k] = u_[k] + qp_sol_.u[k];
  }
  if (!trajectory_finite(x_new, u_new, n_)) {
    fill_output(MpcStatus::kNonFinite, out);
    return MpcStatus::kNonFinite;
  }
  for (int k = 0; k <= n_; ++k) {
    x_[k] = x_new[k];
    if (k < n_) u_[k] = u_new[k];
  }
  status = last_qp_status_ == qp::QpStatus::kSuccess ? MpcStatus::kOk : MpcStatus::kQpMaxIterations;
  fill_output(status, out);
  return status;
}

void TailsitterMpc::fill_output(MpcStatus status, MpcOutput* out) const {
  if (out == nullptr) return;
  out->status = status;
  out->qp_status = last_qp_status_;
  out->qp_iterations = last_qp_info_.iterations;
  out->qp_solve_time_us = last_qp_info_.solve_time_us;
  out->num_stages = n_;
  out->stage_dt_s = dt_;
  if (initialized_ && trajectory_finite(x_, u_, n_)) {
    const StateVec& next = x_[1];
    out->body_rate_radps = next.segment<3>(sidx::kRate);
    out->motor_thrust_n = next.segment<4>(sidx::kThrust);
    out->thrust_accel_mps2 = thrust_accel_mps2(next, params_.model);
    out->thrust_rate_nps = u_[0];
    for (int k = 0; k <= n_; ++k) {
      out->predicted_state[k] = x_[k];
      if (k < n_) out->predicted_input[k] = u_[k];
    }
    return;
  }
  // Nothing to fall back on: hover-hold fallback (zero rates, thrust balancing gravity).
  const double g = std::isfinite(params_.model.gravity_mps2) ? params_.model.gravity_mps2 : 0.0;
  const double m = positive(params_.model.mass_kg) ? params_.model.mass_kg : 0.0;
  out->body_rate_radps.setZero();
  out->thrust_accel_mps2 = g;
  out->motor_thrust_n.setConstant(m * g / 4.0);
  out->thrust_rate_nps.setZero();
  for (int k = 0; k <= kMaxStages; ++k) {
    out->predicted_state[k].setZero();
    if (k < kMaxStages) out->predicted_input[k].setZero();
  }
}

void TailsitterMpc::write_last_qp(std::ostream& os) const {
  qp::write_ocp_qp(os, qp_, &qp_sol_);
}

}  // namespace apflight::mpc
