// SPDX-License-Identifier: BSD-3-Clause
#include "aero/air_angles.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::aero {

bool sanitize_air_velocity(const Eigen::Vector3d& v_in, Eigen::Vector3d* v_out) {
  if (!v_in.allFinite()) return false;
  const double max_abs = v_in.cwiseAbs().maxCoeff();
  if (max_abs <= kMaxAirspeedMps) {  // |v| <= sqrt(3) kMax, squaredNorm cannot overflow
    const double speed = v_in.norm();
    *v_out = speed > kMaxAirspeedMps ? Eigen::Vector3d(v_in * (kMaxAirspeedMps / speed)) : v_in;
    return true;
  }
  const Eigen::Vector3d unit_scaled = v_in / max_abs;  // largest component is +-1
  *v_out = unit_scaled * (kMaxAirspeedMps / unit_scaled.norm());
  return true;
}

AirFlow air_flow(const Eigen::Vector3d& v_air_b_mps) {
  AirFlow flow;
  const double speed = v_air_b_mps.norm();
  flow.angles.airspeed_mps = speed;
  if (!(speed >= kMinAirspeedMps)) return flow;  // also catches NaN
  const double vx = v_air_b_mps.x(), vy = v_air_b_mps.y(), vz = v_air_b_mps.z();
  const double speed_xz = std::sqrt(vx * vx + vz * vz);
  flow.angles.alpha_rad = std::atan2(vz, vx);
  flow.sin_beta = std::clamp(vy / speed, -1.0, 1.0);
  flow.angles.beta_rad = std::asin(flow.sin_beta);
  flow.cos_beta = std::min(speed_xz / speed, 1.0);
  if (speed_xz > 0.0) {  // else pure sideslip: alpha = atan2(0, 0) = 0
    flow.sin_alpha = vz / speed_xz;
    flow.cos_alpha = vx / speed_xz;
  }
  return flow;
}

AirAngles air_angles(const Eigen::Vector3d& v_air_b_mps) {
  return air_flow(v_air_b_mps).angles;
}

Eigen::Vector3d air_velocity_b(double airspeed_mps, double alpha_rad, double beta_rad) {
  const double cb = std::cos(beta_rad);
  return airspeed_mps *
         Eigen::Vector3d(std::cos(alpha_rad) * cb, std::sin(beta_rad), std::sin(alpha_rad) * cb);
}

AeroWrench wrench_at(const AeroModel& model, double airspeed_mps, double alpha_rad,
                     double beta_rad) {
  return model.wrench(air_velocity_b(airspeed_mps, alpha_rad, beta_rad));
}

}  // namespace apflight::aero
