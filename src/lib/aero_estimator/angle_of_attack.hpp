// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Angle of attack from the attitude and the velocity, alpha = atan2(v_Bz, v_Bx) (paper eq.
// def-alpha), with the ground velocity standing in for the air velocity (the framework's
// wind-free assumption). Below min_speed_mps the direction of v is noise: `fallback_rad` instead.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace apflight::aero_estimator {

inline double angle_of_attack_rad(const Eigen::Quaterniond& q_body_to_ned,
                                  const Eigen::Vector3d& velocity_ned_mps, double fallback_rad,
                                  double min_speed_mps = 1e-3) {
  const Eigen::Vector3d v_b = q_body_to_ned.conjugate() * velocity_ned_mps;
  if (!(v_b.squaredNorm() > min_speed_mps * min_speed_mps)) return fallback_rad;
  return std::atan2(v_b.z(), v_b.x());
}

}  // namespace apflight::aero_estimator
