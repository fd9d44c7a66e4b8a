// SPDX-License-Identifier: BSD-3-Clause
#include "plant/plant_params.hpp"

#include <Eigen/Cholesky>

#include <cmath>

#include "validation/checks.hpp"

namespace apflight::sitl {

namespace {
using validation::non_negative;
using validation::positive;
}  // namespace

const char* plant_params_error(const PlantParams& p) {
  if (!positive(p.mass_kg)) return "mass_kg must be finite and > 0";
  if (!p.inertia_kgm2.allFinite()) return "inertia_kgm2 must be finite";
  if (!p.inertia_kgm2.isApprox(p.inertia_kgm2.transpose(), 1e-12))
    return "inertia_kgm2 must be symmetric";
  if (p.inertia_kgm2.llt().info() != Eigen::Success)
    return "inertia_kgm2 must be positive definite";
  if (!std::isfinite(p.gravity_mps2)) return "gravity_mps2 must be finite";
  const MotorGeometry& g = p.geometry;
  if (!std::isfinite(g.arm_y_m) || !std::isfinite(g.arm_z_m) ||
      !std::isfinite(g.torque_coefficient_m)) {
    return "motor geometry must be finite";
  }
  if (!positive(p.motor_curve.max_thrust_n)) return "motor_curve.max_thrust_n must be > 0";
  if (!(p.motor_curve.quadratic_k >= 0.0 && p.motor_curve.quadratic_k <= 1.0)) {
    return "motor_curve.quadratic_k must be in [0, 1]";
  }
  if (!positive(p.motor_time_constant_s)) return "motor_time_constant_s must be > 0";
  if (p.gravity_mps2 > 0.0 &&
      !(aero::thrust_to_weight(p.mass_kg, p.motor_curve.max_thrust_n, p.gravity_mps2) > 1.0)) {
    return "cannot hover: 4 x motor_curve.max_thrust_n does not lift mass_kg x gravity_mps2";
  }
  if (p.rotor_gyro.enabled && (!positive(p.rotor_gyro.rotor_inertia_kgm2) ||
                               !positive(p.rotor_gyro.thrust_coefficient_n_per_radps2))) {
    return "rotor_gyro inertia and thrust coefficient must be > 0";
  }
  const GroundParams& gr = p.ground;
  if (!non_negative(gr.contact_height_m)) return "ground.contact_height_m must be >= 0";
  if (!non_negative(gr.friction_coefficient)) return "ground.friction_coefficient must be >= 0";
  if (!positive(gr.rate_hold_time_constant_s))
    return "ground.rate_hold_time_constant_s must be > 0";
  if (!non_negative(gr.contact_tolerance_m)) return "ground.contact_tolerance_m must be >= 0";
  const IntegratorParams& in = p.integrator;
  if (!positive(in.relative_tolerance) || !positive(in.absolute_tolerance)) {
    return "integrator tolerances must be > 0";
  }
  if (in.max_internal_steps <= 0) return "integrator.max_internal_steps must be > 0";
  if (!non_negative(in.wind_step_restart_threshold_mps)) {
    return "integrator.wind_step_restart_threshold_mps must be >= 0";
  }
  if (!non_negative(in.quaternion_renormalization_threshold)) {
    return "integrator.quaternion_renormalization_threshold must be >= 0";
  }
  if (!(in.retry_initial_step_fraction > 0.0 && in.retry_initial_step_fraction <= 1.0)) {
    return "integrator.retry_initial_step_fraction must be in (0, 1]";
  }
  if (!(p.aero_span_cone_half_angle_rad >= 0.0 && p.aero_span_cone_half_angle_rad < 1.5)) {
    return "aero_span_cone_half_angle_rad must be in [0, 1.5) rad";
  }
  const AeroRateDamping& d = p.aero_rate_damping;
  if (!non_negative(d.air_density_kg_per_m3) || !non_negative(d.reference_area_m2) ||
      !non_negative(d.reference_span_m)) {
    return "aero_rate_damping: density, area and span must be finite and >= 0";
  }
  if (!(d.roll_damping_per_rad <= 0.0 && d.yaw_damping_per_rad <= 0.0) ||
      !std::isfinite(d.roll_damping_per_rad) || !std::isfinite(d.yaw_damping_per_rad)) {
    return "aero_rate_damping: C_lp and C_nr must be finite and <= 0 (damping)";
  }
  return nullptr;
}

void apply_vehicle_description(const aero::VehicleDescription& v, PlantParams* p) {
  p->mass_kg = v.mass_kg;
  p->inertia_kgm2 =
      Eigen::Vector3d(v.inertia_kgm2[0], v.inertia_kgm2[1], v.inertia_kgm2[2]).asDiagonal();
  p->geometry.arm_y_m = v.motor_arm_y_m;
  p->geometry.arm_z_m = v.motor_arm_z_m;
  p->geometry.torque_coefficient_m = v.motor_torque_coefficient_m;
  p->motor_curve = motor::MotorCurve{v.motor_max_thrust_n, v.motor_quadratic_k};
  p->motor_time_constant_s = v.motor_time_constant_s;
  p->aero_rate_damping.reference_area_m2 = v.wing_area_m2;
  p->aero_rate_damping.reference_span_m = v.wing_span_m;
  p->aero_rate_damping.roll_damping_per_rad = v.roll_damping_per_rad;
  p->aero_rate_damping.yaw_damping_per_rad = v.yaw_damping_per_rad;
}

}  // namespace apflight::sitl
