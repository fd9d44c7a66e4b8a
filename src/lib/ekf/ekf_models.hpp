// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Pure kinematic and measurement models of the error-state EKF (no filter state): nominal
// propagation, error-state transition, boxplus/boxminus and measurement Jacobians.
// Kept separate so each model can be tested against finite differences.
#include <cstdint>

#include "ekf/ekf_types.hpp"

namespace apflight::ekf {

Eigen::Matrix3d skew(const Eigen::Vector3d& v);
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& rotvec_rad);  // rotation vector -> unit q
Eigen::Vector3d quat_log(const Eigen::Quaterniond& q);           // unit q -> rotation vector

// IMU sample with its integration interval (dt_s > 0).
struct ImuDelta {
  std::uint64_t time_us = 0;
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
  double dt_s = 0.0;
  bool accel_clipped = false;
};

// x (+) dx and a (-) b with the world-frame attitude error convention (R = Exp(dth) R_est).
NominalState box_plus(const NominalState& x, const StateVector& dx);
StateVector box_minus(const NominalState& a, const NominalState& b);

// Strapdown step: attitude by the exact rotation of the bias-corrected rate, velocity and
// position with the specific force rotated at the mid-interval attitude.
NominalState propagate_nominal(const NominalState& x, const ImuDelta& imu, double gravity_mps2);

// Error-state transition Phi for the step above: dx(k+1) = Phi dx(k) (first order in dx,
// including the dt^2 terms of the position/velocity/attitude coupling).
Covariance error_transition(const NominalState& x, const ImuDelta& imu);

// P <- P + Qd for one step of length dt_s (white IMU noise + bias random walks).
void add_process_noise(Covariance& P, double dt_s, double gyro_noise, double accel_noise,
                       double gyro_bias_rw, double accel_bias_rw, double baro_bias_rw);

template <int M>
struct MeasurementModel {
  Eigen::Matrix<double, M, 1> predicted = Eigen::Matrix<double, M, 1>::Zero();
  Eigen::Matrix<double, M, kNumStates> H = Eigen::Matrix<double, M, kNumStates>::Zero();
};

// GNSS antenna position p + R l and velocity v + R (w x l), w = bias-corrected body rate.
MeasurementModel<3> gnss_position_model(const NominalState& x, const Eigen::Vector3d& lever_body_m);
MeasurementModel<3> gnss_velocity_model(const NominalState& x, const Eigen::Vector3d& gyro_radps,
                                        const Eigen::Vector3d& lever_body_m);
// Baro height -p_z + b.
MeasurementModel<1> baro_model(const NominalState& x);

// Magnetic heading, defined in the WORLD frame so it is valid for every attitude (no Euler
// angles, no singularity in the tail-sitter hover): the measured field is rotated to NED with
// the estimated attitude, and the azimuth of its horizontal part is compared with the
// declination. For R_true = Exp(dth) R_est the innovation is H dth with
//   H = [mx mz, my mz, -(mx^2 + my^2)] / (mx^2 + my^2),   m = earth field direction (NED),
// i.e. mostly yaw (world z) plus the exact inclination coupling to tilt. The noise variance
// is mag_noise^2 / |m_horizontal|^2 (isotropic sensor noise mapped to the azimuth).
struct MagHeadingInnovation {
  bool valid = false;
  double innovation_rad = 0.0;  // measured azimuth - expected, wrapped to (-pi, pi]
  double noise_var_rad2 = 0.0;
  Eigen::Matrix<double, 1, kNumStates> H = Eigen::Matrix<double, 1, kNumStates>::Zero();
};
MagHeadingInnovation mag_heading_innovation(const NominalState& x,
                                            const Eigen::Vector3d& field_body,
                                            const Eigen::Vector3d& earth_field_dir_ned,
                                            double mag_noise, double min_horizontal_ratio);

// Earth field unit vector in NED from declination and inclination.
Eigen::Vector3d earth_field_direction(double declination_rad, double inclination_rad);

// Static alignment (TRIAD, gravity primary, field secondary): attitude from the mean
// specific force and the magnetic field measured at rest. Works for any attitude; fails
// (returns false) if the field is (nearly) parallel to gravity or inputs are degenerate.
bool align_attitude(const Eigen::Vector3d& accel_body_mps2, const Eigen::Vector3d& field_body,
                    const Eigen::Vector3d& earth_field_dir_ned, Eigen::Quaterniond& att_out);

}  // namespace apflight::ekf
