// SPDX-License-Identifier: BSD-3-Clause
#include "ekf/ekf_models.hpp"

#include <cmath>
#include <numbers>

namespace apflight::ekf {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

Matrix3d skew(const Vector3d& v) {
  Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Quaterniond quat_exp(const Vector3d& rotvec_rad) {
  const double angle = rotvec_rad.norm();
  if (angle < 1e-9) {
    // Second-order series; normalised so the result stays unit length.
    return Quaterniond(1.0, 0.5 * rotvec_rad.x(), 0.5 * rotvec_rad.y(), 0.5 * rotvec_rad.z())
        .normalized();
  }
  const double s = std::sin(0.5 * angle) / angle;
  return Quaterniond(std::cos(0.5 * angle), s * rotvec_rad.x(), s * rotvec_rad.y(),
                     s * rotvec_rad.z());
}

Vector3d quat_log(const Quaterniond& q_in) {
  // Shortest rotation: q and -q are the same attitude.
  const Quaterniond q = q_in.w() < 0.0 ? Quaterniond(-q_in.coeffs()) : q_in;
  const Vector3d v = q.vec();
  const double n = v.norm();
  if (n < 1e-12) return 2.0 * v;
  return (2.0 * std::atan2(n, q.w()) / n) * v;
}

NominalState box_plus(const NominalState& x, const StateVector& dx) {
  NominalState y = x;
  y.pos_ned_m += dx.segment<3>(kPos);
  y.vel_ned_mps += dx.segment<3>(kVel);
  y.att = (quat_exp(dx.segment<3>(kAtt)) * x.att).normalized();
  y.gyro_bias_radps += dx.segment<3>(kGyroBias);
  y.accel_bias_mps2 += dx.segment<3>(kAccelBias);
  y.baro_bias_m += dx(kBaroBias);
  return y;
}

StateVector box_minus(const NominalState& a, const NominalState& b) {
  StateVector d;
  d.segment<3>(kPos) = a.pos_ned_m - b.pos_ned_m;
  d.segment<3>(kVel) = a.vel_ned_mps - b.vel_ned_mps;
  d.segment<3>(kAtt) = quat_log(a.att * b.att.conjugate());
  d.segment<3>(kGyroBias) = a.gyro_bias_radps - b.gyro_bias_radps;
  d.segment<3>(kAccelBias) = a.accel_bias_mps2 - b.accel_bias_mps2;
  d(kBaroBias) = a.baro_bias_m - b.baro_bias_m;
  return d;
}

NominalState propagate_nominal(const NominalState& x, const ImuDelta& imu, double gravity_mps2) {
  const double dt = imu.dt_s;
  const Vector3d dtheta = (imu.gyro_radps - x.gyro_bias_radps) * dt;
  const Vector3d f_body = imu.accel_mps2 - x.accel_bias_mps2;
  const Quaterniond half_step = quat_exp(0.5 * dtheta);
  const Quaterniond q_mid = x.att * half_step;
  const Vector3d accel_ned = q_mid * f_body + Vector3d(0.0, 0.0, gravity_mps2);
  NominalState y = x;
  y.att = (q_mid * half_step).normalized();
  y.vel_ned_mps = x.vel_ned_mps + accel_ned * dt;
  y.pos_ned_m = x.pos_ned_m + x.vel_ned_mps * dt + 0.5 * dt * dt * accel_ned;
  return y;
}

Covariance error_transition(const NominalState& x, const ImuDelta& imu) {
  const double dt = imu.dt_s;
  const Vector3d dtheta = (imu.gyro_radps - x.gyro_bias_radps) * dt;
  const Matrix3d r_mid = (x.att * quat_exp(0.5 * dtheta)).toRotationMatrix();
  const Vector3d f_ned = r_mid * (imu.accel_mps2 - x.accel_bias_mps2);
  const Matrix3d f_skew = skew(f_ned);
  const Matrix3d I3 = Matrix3d::Identity();

  Covariance phi = Covariance::Identity();
  phi.block<3, 3>(kPos, kVel) = I3 * dt;
  phi.block<3, 3>(kPos, kAtt) = -0.5 * dt * dt * f_skew;
  phi.block<3, 3>(kPos, kAccelBias) = -0.5 * dt * dt * r_mid;
  phi.block<3, 3>(kVel, kAtt) = -dt * f_skew;
  phi.block<3, 3>(kVel, kGyroBias) = 0.5 * dt * dt * f_skew * r_mid;
  phi.block<3, 3>(kVel, kAccelBias) = -dt * r_mid;
  phi.block<3, 3>(kAtt, kGyroBias) = -dt * r_mid;
  return phi;
}

void add_process_noise(Covariance& P, double dt_s, double gyro_noise, double accel_noise,
                       double gyro_bias_rw, double accel_bias_rw, double baro_bias_rw) {
  // Isotropic white noise: the body->world rotation drops out of G Q G^T.
  const double qa = accel_noise * accel_noise;
  const double qg = gyro_noise * gyro_noise * dt_s;
  const double qbg = gyro_bias_rw * gyro_bias_rw * dt_s;
  const double qba = accel_bias_rw * accel_bias_rw * dt_s;
  for (int i = 0; i < 3; ++i) {
    P(kPos + i, kPos + i) += qa * dt_s * dt_s * dt_s / 3.0;
    P(kPos + i, kVel + i) += qa * dt_s * dt_s / 2.0;
    P(kVel + i, kPos + i) += qa * dt_s * dt_s / 2.0;
    P(kVel + i, kVel + i) += qa * dt_s;
    P(kAtt + i, kAtt + i) += qg;
    P(kGyroBias + i, kGyroBias + i) += qbg;
    P(kAccelBias + i, kAccelBias + i) += qba;
  }
  P(kBaroBias, kBaroBias) += baro_bias_rw * baro_bias_rw * dt_s;
}

MeasurementModel<3> gnss_position_model(const NominalState& x, const Vector3d& lever_body_m) {
  MeasurementModel<3> m;
  const Vector3d lever_ned = x.att * lever_body_m;
  m.predicted = x.pos_ned_m + lever_ned;
  m.H.block<3, 3>(0, kPos).setIdentity();
  m.H.block<3, 3>(0, kAtt) = -skew(lever_ned);
  return m;
}

MeasurementModel<3> gnss_velocity_model(const NominalState& x, const Vector3d& gyro_radps,
                                        const Vector3d& lever_body_m) {
  MeasurementModel<3> m;
  const Matrix3d R = x.att.toRotationMatrix();
  const Vector3d rate = gyro_radps - x.gyro_bias_radps;
  const Vector3d lever_vel_ned = R * rate.cross(lever_body_m);
  m.predicted = x.vel_ned_mps + lever_vel_ned;
  m.H.block<3, 3>(0, kVel).setIdentity();
  m.H.block<3, 3>(0, kAtt) = -skew(lever_vel_ned);
  m.H.block<3, 3>(0, kGyroBias) = R * skew(lever_body_m);
  return m;
}

MeasurementModel<1> baro_model(const NominalState& x) {
  MeasurementModel<1> m;
  m.predicted(0) = -x.pos_ned_m.z() + x.baro_bias_m;
  m.H(0, kPos + 2) = -1.0;
  m.H(0, kBaroBias) = 1.0;
  return m;
}

Vector3d earth_field_direction(double declination_rad, double inclination_rad) {
  return Vector3d(std::cos(inclination_rad) * std::cos(declination_rad),
                  std::cos(inclination_rad) * std::sin(declination_rad), std::sin(inclination_rad));
}

MagHeadingInnovation mag_heading_innovation(const NominalState& x, const Vector3d& field_body,
                                            const Vector3d& earth_field_dir_ned, double mag_noise,
                                            double min_horizontal_ratio) {
  MagHeadingInnovation out;
  const Vector3d m_ned = x.att * field_body;
  const double horiz = std::hypot(m_ned.x(), m_ned.y());
  const double norm = m_ned.norm();
  const Vector3d& e = earth_field_dir_ned;
  const double e_h2 = e.x() * e.x() + e.y() * e.y();
  if (!std::isfinite(norm) || norm <= 0.0 || horiz < min_horizontal_ratio * norm || e_h2 < 1e-6) {
    return out;
  }
  const double measured = std::atan2(m_ned.y(), m_ned.x());
  const double expected = std::atan2(e.y(), e.x());
  out.innovation_rad = std::remainder(measured - expected, 2.0 * std::numbers::pi);
  out.noise_var_rad2 = mag_noise * mag_noise / (horiz * horiz);
  out.H(0, kAtt + 0) = e.x() * e.z() / e_h2;
  out.H(0, kAtt + 1) = e.y() * e.z() / e_h2;
  out.H(0, kAtt + 2) = -1.0;
  out.valid = std::isfinite(out.innovation_rad) && out.noise_var_rad2 > 0.0;
  return out;
}

bool align_attitude(const Vector3d& accel_body_mps2, const Vector3d& field_body,
                    const Vector3d& earth_field_dir_ned, Quaterniond& att_out) {
  const double f_norm = accel_body_mps2.norm();
  if (!std::isfinite(f_norm) || f_norm < 1e-3 || !field_body.allFinite()) return false;
  // At rest the specific force is -g: "down" in body axes is -f / |f|.
  const Vector3d b1 = -accel_body_mps2 / f_norm;
  const Vector3d b2_raw = b1.cross(field_body);
  const Vector3d w1(0.0, 0.0, 1.0);
  const Vector3d w2_raw = w1.cross(earth_field_dir_ned);
  const double b2_n = b2_raw.norm();
  const double w2_n = w2_raw.norm();
  // Field within ~3 deg of the vertical gives no usable heading.
  if (b2_n < 0.05 * field_body.norm() || w2_n < 0.05 * earth_field_dir_ned.norm()) return false;
  const Vector3d b2 = b2_raw / b2_n;
  const Vector3d w2 = w2_raw / w2_n;
  Matrix3d B;
  Matrix3d W;
  B << b1, b2, b1.cross(b2);
  W << w1, w2, w1.cross(w2);
  att_out = Quaterniond(Matrix3d(W * B.transpose())).normalized();
  return true;
}

}  // namespace apflight::ekf
