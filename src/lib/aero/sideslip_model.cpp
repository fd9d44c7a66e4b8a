// SPDX-License-Identifier: BSD-3-Clause
#include "aero/sideslip_model.hpp"

#include <cmath>

#include "aero/air_angles.hpp"

namespace apflight::aero {

const char* sideslip_params_error(const SideslipParams& p) {
  const double values[] = {p.air_density_kg_per_m3, p.reference_area_m2,
                           p.reference_span_m,      p.side_force_slope_per_rad,
                           p.side_force_broadside,  p.yaw_moment_slope_per_rad,
                           p.yaw_moment_broadside,  p.roll_centre_shift};
  for (double v : values) {
    if (!std::isfinite(v)) return "sideslip: non-finite coefficient";
  }
  if (!(p.air_density_kg_per_m3 > 0.0 && p.reference_area_m2 > 0.0 && p.reference_span_m > 0.0)) {
    return "sideslip: air density, reference area and span must be > 0";
  }
  if (p.side_force_broadside < 0.0) return "sideslip: side_force_broadside must be >= 0";
  return nullptr;
}

AeroWrench sideslip_wrench(const SideslipParams& p, const Eigen::Vector3d& v_air_b_mps,
                           double wing_normal_force_b_n) {
  AeroWrench out;
  Eigen::Vector3d v;
  if (!sanitize_air_velocity(v_air_b_mps, &v)) return out;
  const double vy = v.y();
  const double speed = v.norm();
  if (vy == 0.0 || !(speed > 0.0)) return out;
  const double speed_xz = std::sqrt(v.x() * v.x() + v.z() * v.z());
  const double half_rho_s = 0.5 * p.air_density_kg_per_m3 * p.reference_area_m2;
  const double potential = vy * speed_xz;      // V^2 sin(beta) cos(beta)
  const double crossflow = vy * std::abs(vy);  // V^2 sin(beta) |sin(beta)|
  out.force_b_n.y() =
      half_rho_s * (p.side_force_slope_per_rad * potential - p.side_force_broadside * crossflow);
  out.moment_b_nm.z() =
      half_rho_s * p.reference_span_m *
      (p.yaw_moment_slope_per_rad * potential + p.yaw_moment_broadside * crossflow);
  if (std::isfinite(wing_normal_force_b_n)) {
    out.moment_b_nm.x() =
        p.roll_centre_shift * p.reference_span_m * (vy / speed) * wing_normal_force_b_n;
  }
  return out;
}

std::unique_ptr<SideslipAirframe> SideslipAirframe::create(std::unique_ptr<AeroModel> base,
                                                           const SideslipParams& params,
                                                           std::string* error) {
  if (!base) {
    if (error) *error = "sideslip: no base model";
    return nullptr;
  }
  if (const char* why = sideslip_params_error(params)) {
    if (error) *error = why;
    return nullptr;
  }
  return std::unique_ptr<SideslipAirframe>(new SideslipAirframe(std::move(base), params));
}

AeroWrench SideslipAirframe::wrench(const Eigen::Vector3d& v_air_b_mps) const {
  AeroWrench out = base_->wrench(v_air_b_mps);
  const AeroWrench side = sideslip_wrench(params_, v_air_b_mps, out.force_b_n.z());
  out.force_b_n += side.force_b_n;
  out.moment_b_nm += side.moment_b_nm;
  return out;
}

}  // namespace apflight::aero
