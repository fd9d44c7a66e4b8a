// SPDX-License-Identifier: BSD-3-Clause
#include "plant/continuous_aero.hpp"

#include <cmath>

namespace apflight::sitl {

namespace {
// 0 at 0, 1 at 1, first and second derivatives 0 at both ends.
double smootherstep(double s) {
  if (s <= 0.0) return 0.0;
  if (s >= 1.0) return 1.0;
  return s * s * s * (s * (6.0 * s - 15.0) + 10.0);
}
}  // namespace

aero::AeroWrench continuous_wrench(const aero::AeroModel& model, const Eigen::Vector3d& v_air_b_mps,
                                   double cone_half_angle_rad) {
  const aero::AeroWrench exact = model.wrench(v_air_b_mps);
  if (!(cone_half_angle_rad > 0.0) || !v_air_b_mps.allFinite()) return exact;
  const double speed = v_air_b_mps.norm();
  if (!(speed > 0.0)) return exact;
  const double speed_xz = std::hypot(v_air_b_mps.x(), v_air_b_mps.z());
  // s = sin(angle from the span axis) / sin(cone half-angle).
  const double blend = smootherstep(speed_xz / (speed * std::sin(cone_half_angle_rad)));
  if (blend >= 1.0) return exact;
  const aero::AeroWrench on_axis =
      model.wrench(Eigen::Vector3d(speed_xz, v_air_b_mps.y(), 0.0));  // alpha = 0, same V, beta
  aero::AeroWrench out;
  out.force_b_n = on_axis.force_b_n + blend * (exact.force_b_n - on_axis.force_b_n);
  out.moment_b_nm = on_axis.moment_b_nm + blend * (exact.moment_b_nm - on_axis.moment_b_nm);
  return out;
}

}  // namespace apflight::sitl
