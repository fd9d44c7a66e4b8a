// SPDX-License-Identifier: BSD-3-Clause
#include "plant/plant_dynamics.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "aero/air_angles.hpp"
#include "plant/continuous_aero.hpp"
#include "plant/thrust_mixing.hpp"

namespace apflight::sitl {

TailsitterDynamics::TailsitterDynamics(const PlantParams& params, const aero::AeroModel* aero)
    : params_(params),
      aero_(aero),
      mixing_(thrust_mixing_matrix(params.geometry)),
      inertia_inv_(params.inertia_kgm2.inverse()),
      spin_dir_(rotor_spin_directions()),
      inv_mass_(1.0 / params.mass_kg),
      inv_rate_hold_tau_(1.0 / params.ground.rate_hold_time_constant_s) {
  // rho S b^2 / 4 * (C_lp, 0, C_nr): moment per (airspeed x body rate).
  const AeroRateDamping& d = params.aero_rate_damping;
  const double scale = 0.25 * d.air_density_kg_per_m3 * d.reference_area_m2 * d.reference_span_m *
                       d.reference_span_m;
  damping_per_speed_ = scale * Eigen::Vector3d(d.roll_damping_per_rad, 0.0, d.yaw_damping_per_rad);
}

double TailsitterDynamics::damping_speed(const Eigen::Vector3d& v_air_b) {
  // Saturated as the airframe models' speed (air_angles.hpp), so every finite state stays finite.
  return v_air_b.allFinite() ? std::min(v_air_b.norm(), aero::kMaxAirspeedMps) : 0.0;
}

bool TailsitterDynamics::derivative(const double* x, const Eigen::Vector4d& f, const HeldInputs& u,
                                    double* x_dot, DynamicsDetail* detail) const {
  namespace si = state_index;
  const Eigen::Map<const Eigen::Vector3d> v(x + si::kVelocity);
  const Eigen::Map<const Eigen::Vector3d> w(x + si::kBodyRate);
  const double qw = x[si::kQuaternion];
  const double qx = x[si::kQuaternion + 1];
  const double qy = x[si::kQuaternion + 2];
  const double qz = x[si::kQuaternion + 3];
  const double q_norm2 = qw * qw + qx * qx + qy * qy + qz * qz;
  if (!(q_norm2 > 1e-12) || !std::isfinite(q_norm2)) return false;

  // The rotation uses the normalised quaternion; the kinematics below preserve |q| analytically,
  // the plant renormalises the small numerical drift between steps.
  const double q_scale = 1.0 / std::sqrt(q_norm2);
  const Eigen::Matrix3d rot =
      Eigen::Quaterniond(qw * q_scale, qx * q_scale, qy * q_scale, qz * q_scale).toRotationMatrix();

  const Eigen::Vector3d v_air_b = rot.transpose() * (v - u.wind_ned_mps);
  aero::AeroWrench aero;
  if (aero_ != nullptr) {
    aero = continuous_wrench(*aero_, v_air_b, params_.aero_span_cone_half_angle_rad);
    aero.moment_b_nm += damping_per_speed_.cwiseProduct(w) * damping_speed(v_air_b);
  }

  const Eigen::Vector4d thrust_wrench = mixing_ * f;  // [F_x, M_x, M_y, M_z]
  Eigen::Vector3d force_b = aero.force_b_n;
  force_b.x() += thrust_wrench(0);
  Eigen::Vector3d moment_b = thrust_wrench.tail<3>() + aero.moment_b_nm;

  const RotorGyroParams& gyro = params_.rotor_gyro;
  if (gyro.enabled) {
    double h_x = 0.0;  // rotor angular momentum along x_B
    for (int i = 0; i < kNumMotors; ++i) {
      h_x += spin_dir_(i) * std::sqrt(std::max(f(i), 0.0) / gyro.thrust_coefficient_n_per_radps2);
    }
    h_x *= gyro.rotor_inertia_kgm2;
    moment_b -= w.cross(Eigen::Vector3d(h_x, 0.0, 0.0));
  }

  Eigen::Vector3d accel = rot * (force_b * inv_mass_);
  accel.z() += params_.gravity_mps2;
  const Eigen::Vector3d accel_free = accel;

  Eigen::Map<Eigen::Vector3d> p_dot(x_dot + si::kPosition);
  Eigen::Map<Eigen::Vector3d> v_dot(x_dot + si::kVelocity);
  Eigen::Map<Eigen::Vector3d> w_dot(x_dot + si::kBodyRate);
  p_dot = v;
  if (u.ground_contact) {
    accel.z() = std::min(accel.z(), 0.0);           // the normal force only pushes up
    if (u.ground_stick) accel.head<2>().setZero();  // static friction
    w_dot = -inv_rate_hold_tau_ * w;
  } else {
    const Eigen::Matrix3d& inertia = params_.inertia_kgm2;
    w_dot = inertia_inv_ * (moment_b - w.cross(inertia * w));
  }
  v_dot = accel;

  // q_dot = 1/2 q (x) (0, omega)
  x_dot[si::kQuaternion] = -0.5 * (qx * w.x() + qy * w.y() + qz * w.z());
  x_dot[si::kQuaternion + 1] = 0.5 * (qw * w.x() + qy * w.z() - qz * w.y());
  x_dot[si::kQuaternion + 2] = 0.5 * (qw * w.y() + qz * w.x() - qx * w.z());
  x_dot[si::kQuaternion + 3] = 0.5 * (qw * w.z() + qx * w.y() - qy * w.x());

  double sum = 0.0;  // one finiteness check for all derivatives (NaN/inf propagate into the sum)
  for (int i = 0; i < si::kSize; ++i) sum += x_dot[i] * 0.0;
  if (!std::isfinite(sum)) return false;

  if (detail != nullptr) {
    detail->acceleration_ned_mps2 = accel;
    detail->free_acceleration_ned_mps2 = accel_free;
    Eigen::Vector3d specific_ned = accel;
    specific_ned.z() -= params_.gravity_mps2;
    detail->specific_force_b_mps2 = rot.transpose() * specific_ned;
    detail->air_velocity_b_mps = v_air_b;
    detail->aero_wrench = aero;
  }
  return true;
}

}  // namespace apflight::sitl
