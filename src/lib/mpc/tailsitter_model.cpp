// SPDX-License-Identifier: BSD-3-Clause
#include "mpc/tailsitter_model.hpp"

#include <cmath>

#include "mpc/quaternion_chart.hpp"
#include "validation/checks.hpp"

namespace apflight::mpc {

namespace {

using validation::positive;

// Columns x_b and z_b of R(q) and their derivatives with respect to (w, x, y, z). The
// unit-quaternion formula is used as is for the slightly non-unit RK4 stage values: the
// sensitivities are those of exactly this computation, and the result is renormalised per stage.
struct BodyAxes {
  Eigen::Vector3d xb, zb;
  Eigen::Matrix<double, 3, 4> dxb, dzb;
};

BodyAxes body_axes(const Eigen::Vector4d& q) {
  const double w = q(0), x = q(1), y = q(2), z = q(3);
  BodyAxes a;
  a.xb << 1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y);
  a.zb << 2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y);
  a.dxb << 0.0, 0.0, -4.0 * y, -4.0 * z,   //
      2.0 * z, 2.0 * y, 2.0 * x, 2.0 * w,  //
      -2.0 * y, 2.0 * z, -2.0 * w, 2.0 * x;
  a.dzb << 2.0 * y, 2.0 * z, 2.0 * w, 2.0 * x,  //
      -2.0 * x, -2.0 * w, 2.0 * z, 2.0 * y,     //
      0.0, -4.0 * x, -4.0 * y, 0.0;
  return a;
}

// Right-multiplication matrix of (0, omega): q (x) (0, omega) = omega_matrix(omega) q.
Eigen::Matrix4d omega_matrix(const Eigen::Vector3d& om) {
  Eigen::Matrix4d m;
  m << 0.0, -om.x(), -om.y(), -om.z(),  //
      om.x(), 0.0, om.z(), -om.y(),     //
      om.y(), -om.z(), 0.0, om.x(),     //
      om.z(), om.y(), -om.x(), 0.0;
  return m;
}

}  // namespace

bool valid(const MpcModelParams& p) {
  return positive(p.mass_kg) && positive(p.inertia_kgm2.x()) && positive(p.inertia_kgm2.y()) &&
         positive(p.inertia_kgm2.z()) && std::isfinite(p.arm_y_m) && std::isfinite(p.arm_z_m) &&
         std::isfinite(p.torque_coeff_m) && (p.torque_signs.array().abs() == 1.0).all() &&
         std::isfinite(p.gravity_mps2) && std::isfinite(p.cz_alpha_gain_per_m_rad) &&
         positive(p.alpha_dot_speed_reg_mps);
}

Eigen::Quaterniond attitude(const StateVec& s) {
  return vec_to_quat(s.segment<4>(sidx::kQuat)).normalized();
}

double thrust_accel_mps2(const StateVec& s, const MpcModelParams& p) {
  return s.segment<4>(sidx::kThrust).sum() / p.mass_kg;
}

StateVec boxplus(const StateVec& s, const ErrorVec& ds) {
  StateVec r;
  r.head<6>() = s.head<6>() + ds.head<6>();
  const Eigen::Quaterniond q = (attitude(s) * quat_exp(ds.segment<3>(eidx::kAtt))).normalized();
  r.segment<4>(sidx::kQuat) = quat_to_vec(q);
  r.tail<8>() = s.tail<8>() + ds.tail<8>();
  return r;
}

ErrorVec boxminus(const StateVec& s1, const StateVec& s0) {
  ErrorVec d;
  d.head<6>() = s1.head<6>() - s0.head<6>();
  d.segment<3>(eidx::kAtt) = quat_log(vec_to_quat(s0.segment<4>(sidx::kQuat)).conjugate() *
                                      vec_to_quat(s1.segment<4>(sidx::kQuat)));
  d.tail<8>() = s1.tail<8>() - s0.tail<8>();
  return d;
}

TailsitterModel::TailsitterModel(const MpcModelParams& p) : p_(p) {
  inertia_inv_ = p_.inertia_kgm2.cwiseInverse();
  const double cm = p_.torque_coeff_m, dz = p_.arm_z_m, dy = p_.arm_y_m;
  moment_matrix_.row(0) = cm * p_.torque_signs.transpose();
  moment_matrix_.row(1) << dz, -dz, dz, -dz;
  moment_matrix_.row(2) << -dy, -dy, dy, dy;
}

void TailsitterModel::evaluate(const StateVec& s, const InputVec& u, const Sensitivity* S,
                               StateVec* f, Sensitivity* fS) const {
  const Eigen::Vector3d v = s.segment<3>(sidx::kVel);
  const Eigen::Vector3d va = v - wind_ned_mps_;  // air-relative: the wind is constant (dva/dv = I)
  const Eigen::Vector4d q = s.segment<4>(sidx::kQuat);
  const Eigen::Vector3d om = s.segment<3>(sidx::kRate);
  const double cz = s(sidx::kCz);
  const Eigen::Vector4d fc = s.segment<4>(sidx::kThrust);
  const double g = p_.gravity_mps2;
  const double inv_m = 1.0 / p_.mass_kg;
  const double kappa = p_.cz_alpha_gain_per_m_rad;

  const BodyAxes ax = body_axes(q);
  const double a_t = fc.sum() * inv_m;
  const double v2 = va.squaredNorm();
  const Eigen::Vector3d j_om = p_.inertia_kgm2.cwiseProduct(om);
  const Eigen::Matrix4d om_mat = omega_matrix(om);

  // alpha_dot = Omega_By + (a_Bz cos(alpha) - a_Bx sin(alpha)) / V with a = g + a_p the
  // acceleration, a_B = R^T a. Using cos(alpha) = v_Bx / V, sin(alpha) = v_Bz / V (coordinated
  // flight, v_By ~ 0) the aerodynamic term is (a_Bz v_Bx - a_Bx v_Bz) / V^2; the denominator
  // V^2 + v_reg^2 keeps it smooth and bounded (|.| <= |a| / (2 v_reg)) through hover, where
  // alpha is undefined, and changes it by less than 3 % above V = 6 v_reg.
  const double v_bx = va.dot(ax.xb), v_bz = va.dot(ax.zb);
  const double a_bx = g * ax.xb.z() + a_t;      // (R^T g e_z)_x + a_T
  const double a_bz = g * ax.zb.z() + cz * v2;  // (R^T g e_z)_z + c_z V^2
  const double num = a_bz * v_bx - a_bx * v_bz;
  const double den = v2 + p_.alpha_dot_speed_reg_mps * p_.alpha_dot_speed_reg_mps;

  f->segment<3>(sidx::kPos) = v;
  f->segment<3>(sidx::kVel) =
      Eigen::Vector3d(0.0, 0.0, g) + a_t * ax.xb + cz * v2 * ax.zb + external_accel_mps2_;
  f->segment<4>(sidx::kQuat) = 0.5 * om_mat * q;
  f->segment<3>(sidx::kRate) = inertia_inv_.cwiseProduct(moment_matrix_ * fc - om.cross(j_om));
  (*f)(sidx::kCz) = kappa * (om.y() + num / den);
  f->segment<4>(sidx::kThrust) = u;

  if (S == nullptr || fS == nullptr) return;

  const auto S_v = S->middleRows<3>(sidx::kVel);
  const auto S_q = S->middleRows<4>(sidx::kQuat);
  const auto S_om = S->middleRows<3>(sidx::kRate);
  const auto S_cz = S->row(sidx::kCz);
  const auto S_fc = S->middleRows<4>(sidx::kThrust);
  const Eigen::Matrix<double, 1, kNe + kNu> S_fc_sum = S_fc.colwise().sum();

  // p-dot = v
  fS->middleRows<3>(sidx::kPos) = S_v;

  // v-dot = g + a_T x_b + c_z V^2 z_b
  const Eigen::Matrix3d dvdot_dv = (2.0 * cz) * ax.zb * va.transpose();
  const Eigen::Matrix<double, 3, 4> dvdot_dq = a_t * ax.dxb + (cz * v2) * ax.dzb;
  fS->middleRows<3>(sidx::kVel).noalias() = dvdot_dv * S_v + dvdot_dq * S_q;
  fS->middleRows<3>(sidx::kVel).noalias() += (v2 * ax.zb) * S_cz + (inv_m * ax.xb) * S_fc_sum;

  // q-dot = 0.5 q (x) (0, Omega)
  fS->middleRows<4>(sidx::kQuat).noalias() = (0.5 * om_mat) * S_q;
  const Eigen::Matrix<double, 4, 3> dqdot_dom =
      0.5 * quat_xi(Eigen::Quaterniond(q(0), q(1), q(2), q(3)));
  fS->middleRows<4>(sidx::kQuat).noalias() += dqdot_dom * S_om;

  // Omega-dot = J^-1 (M f_c - Omega x J Omega)
  const Eigen::Matrix3d domdot_dom =
      inertia_inv_.asDiagonal() *
      (skew(j_om) - skew(om) * p_.inertia_kgm2.asDiagonal().toDenseMatrix());
  const Eigen::Matrix<double, 3, 4> domdot_dfc = inertia_inv_.asDiagonal() * moment_matrix_;
  fS->middleRows<3>(sidx::kRate).noalias() = domdot_dom * S_om + domdot_dfc * S_fc;

  // c_z-dot = kappa (Omega_y + num / den)
  const double inv_den = 1.0 / den;
  const Eigen::RowVector3d dnum_dv =
      (a_bz * ax.xb + (2.0 * cz * v_bx) * va - a_bx * ax.zb).transpose();
  const Eigen::RowVector4d dnum_dq = (v_bx * g) * ax.dzb.row(2) + a_bz * (va.transpose() * ax.dxb) -
                                     (v_bz * g) * ax.dxb.row(2) - a_bx * (va.transpose() * ax.dzb);
  const double dnum_dcz = v2 * v_bx;
  const double dnum_dfc = -v_bz * inv_m;  // same for every motor
  const Eigen::RowVector3d dczdot_dv =
      kappa * (dnum_dv * inv_den - (2.0 * num * inv_den * inv_den) * va.transpose());
  const Eigen::RowVector4d dczdot_dq = (kappa * inv_den) * dnum_dq;
  fS->row(sidx::kCz).noalias() = dczdot_dv * S_v + dczdot_dq * S_q;
  fS->row(sidx::kCz) += kappa * S_om.row(1) + (kappa * inv_den * dnum_dcz) * S_cz +
                        (kappa * inv_den * dnum_dfc) * S_fc_sum;

  // f_c-dot = u
  fS->middleRows<4>(sidx::kThrust).setZero();
  fS->block<4, 4>(sidx::kThrust, kNe).setIdentity();
}

void TailsitterModel::set_wind(const Eigen::Vector3d& wind_ned_mps) {
  for (int i = 0; i < 3; ++i)
    wind_ned_mps_[i] = std::isfinite(wind_ned_mps[i]) ? wind_ned_mps[i] : 0.0;
}

void TailsitterModel::set_external_acceleration(const Eigen::Vector3d& accel_ned_mps2) {
  for (int i = 0; i < 3; ++i)
    external_accel_mps2_[i] = std::isfinite(accel_ned_mps2[i]) ? accel_ned_mps2[i] : 0.0;
}

StateVec TailsitterModel::derivative(const StateVec& s, const InputVec& u) const {
  StateVec f;
  evaluate(s, u, nullptr, &f, nullptr);
  return f;
}

StateVec TailsitterModel::step(const StateVec& s, const InputVec& u, double dt_s,
                               int substeps) const {
  const double h = dt_s / substeps;
  StateVec x = s;
  x.segment<4>(sidx::kQuat).normalize();
  StateVec k1, k2, k3, k4;
  for (int i = 0; i < substeps; ++i) {
    evaluate(x, u, nullptr, &k1, nullptr);
    evaluate(x + 0.5 * h * k1, u, nullptr, &k2, nullptr);
    evaluate(x + 0.5 * h * k2, u, nullptr, &k3, nullptr);
    evaluate(x + h * k3, u, nullptr, &k4, nullptr);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  x.segment<4>(sidx::kQuat).normalize();
  return x;
}

StateVec TailsitterModel::linearize(const StateVec& s_lin, const InputVec& u_lin,
                                    const StateVec& s_next_lin, double dt_s, int substeps,
                                    StateJacobian* A, InputJacobian* B, ErrorVec* gap) const {
  // Sensitivity of the state to z = (ds_k, du_k) at z = 0.
  Sensitivity S = Sensitivity::Zero();
  S.block<6, 6>(sidx::kPos, eidx::kPos).setIdentity();
  S.block<4, 3>(sidx::kQuat, eidx::kAtt) = 0.5 * quat_xi(attitude(s_lin));
  S.block<8, 8>(sidx::kRate, eidx::kRate).setIdentity();

  const double h = dt_s / substeps;
  StateVec x = s_lin;
  x.segment<4>(sidx::kQuat).normalize();
  StateVec k1, k2, k3, k4;
  Sensitivity K1, K2, K3, K4, Si;
  for (int i = 0; i < substeps; ++i) {
    evaluate(x, u_lin, &S, &k1, &K1);
    StateVec xi = x + 0.5 * h * k1;
    Si = S + 0.5 * h * K1;
    evaluate(xi, u_lin, &Si, &k2, &K2);
    xi = x + 0.5 * h * k2;
    Si = S + 0.5 * h * K2;
    evaluate(xi, u_lin, &Si, &k3, &K3);
    xi = x + h * k3;
    Si = S + h * K3;
    evaluate(xi, u_lin, &Si, &k4, &K4);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    S += (h / 6.0) * (K1 + 2.0 * K2 + 2.0 * K3 + K4);
  }

  // Attitude rows: normalisation n = q / |q|, then the chart at the next linearisation point,
  // dtheta_{k+1} = Log(qbar_{k+1}^* (x) n) = Log(Exp(b) Exp(eps)) ~= b + Jr^{-1}(b) eps with
  // eps = 2 Xi(n)^T dq / |q| (the radial part of dq drops out because Xi(n)^T n = 0).
  const double q_norm = x.segment<4>(sidx::kQuat).norm();
  const Eigen::Quaterniond n = vec_to_quat(x.segment<4>(sidx::kQuat) / q_norm);
  x.segment<4>(sidx::kQuat) = quat_to_vec(n);
  *gap = boxminus(x, s_next_lin);
  const Eigen::Matrix<double, 3, 4> chart =
      right_jacobian_inverse(gap->segment<3>(eidx::kAtt)) * (2.0 / q_norm) * quat_xi(n).transpose();

  Eigen::Matrix<double, kNe, kNe + kNu> E;
  E.topRows<6>() = S.topRows<6>();
  E.middleRows<3>(eidx::kAtt).noalias() = chart * S.middleRows<4>(sidx::kQuat);
  E.bottomRows<8>() = S.bottomRows<8>();
  *A = E.leftCols<kNe>();
  *B = E.rightCols<kNu>();
  return x;
}

}  // namespace apflight::mpc
