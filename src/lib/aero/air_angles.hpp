// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Relative-wind angles shared by the airframe models, and the wrench_at() convenience.
//   V = |v_B|, alpha = atan2(v_Bz, v_Bx), beta = asin(v_By / V), alpha = beta = 0 below 0.5 m/s.
#include <Eigen/Core>

#include "aero/aero_model.hpp"

namespace apflight::aero {

// Airspeeds above this are saturated (direction kept) before any model is evaluated: no model
// is meaningful there, and it keeps every output finite for every finite input (V^2 would
// overflow past ~1e154 m/s).
inline constexpr double kMaxAirspeedMps = 1000.0;

// Sanitised air velocity: non-finite components give false (the caller returns a zero wrench);
// otherwise *v_out is v_in with its magnitude limited to kMaxAirspeedMps.
bool sanitize_air_velocity(const Eigen::Vector3d& v_in, Eigen::Vector3d* v_out);

// Angles of a sanitised air velocity (see sanitize_air_velocity). asin's argument is clamped.
AirAngles air_angles(const Eigen::Vector3d& v_air_b_mps);

// The angles with their sines and cosines, taken from the velocity components directly
// (sin(alpha) = v_z / |v_xz|, cos(beta) = |v_xz| / V, ...) instead of four more libm calls.
// Below kMinAirspeedMps: angles 0, sines 0, cosines 1.
struct AirFlow {
  AirAngles angles;
  double sin_alpha = 0.0, cos_alpha = 1.0;
  double sin_beta = 0.0, cos_beta = 1.0;
};
AirFlow air_flow(const Eigen::Vector3d& v_air_b_mps);

// Inverse of air_angles: v_B = V [cos(a) cos(b), sin(b), sin(a) cos(b)].
Eigen::Vector3d air_velocity_b(double airspeed_mps, double alpha_rad, double beta_rad);

// The wrench of `model` at airspeed V and angles (alpha, beta): model.wrench(air_velocity_b(...)).
// Angles outside (-pi, pi] x [-pi/2, pi/2] are therefore wrapped to the equivalent airflow.
AeroWrench wrench_at(const AeroModel& model, double airspeed_mps, double alpha_rad,
                     double beta_rad);

}  // namespace apflight::aero
