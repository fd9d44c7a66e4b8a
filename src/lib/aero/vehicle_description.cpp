// SPDX-License-Identifier: BSD-3-Clause
#include "aero/vehicle_description.hpp"

#include <cmath>

#include "constants/constants.hpp"
#include "validation/checks.hpp"

namespace apflight::aero {

namespace {
using validation::positive;
}  // namespace

double thrust_to_weight(double mass_kg, double motor_max_thrust_n, double gravity_mps2) {
  return kVehicleMotors * motor_max_thrust_n / (mass_kg * gravity_mps2);
}

const char* vehicle_description_error(const VehicleDescription& v) {
  if (!positive(v.mass_kg)) return "mass_kg must be finite and > 0";
  const auto& i = v.inertia_kgm2;
  if (!positive(i[0]) || !positive(i[1]) || !positive(i[2])) {
    return "inertia_kgm2 entries must be finite and > 0";
  }
  // Principal moments of a rigid body satisfy the triangle inequality.
  if (i[0] > i[1] + i[2] || i[1] > i[0] + i[2] || i[2] > i[0] + i[1]) {
    return "inertia_kgm2 is not a rigid body's (each entry must be <= the sum of the other two)";
  }
  if (!positive(v.motor_arm_y_m) || !positive(v.motor_arm_z_m)) {
    return "motor_arm_y_m and motor_arm_z_m must be finite and > 0";
  }
  if (!(std::isfinite(v.motor_torque_coefficient_m) && v.motor_torque_coefficient_m >= 0.0)) {
    return "motor_torque_coefficient_m must be finite and >= 0";
  }
  if (!positive(v.motor_max_thrust_n)) return "motor_max_thrust_n must be finite and > 0";
  if (!(v.motor_quadratic_k >= 0.0 && v.motor_quadratic_k <= 1.0)) {
    return "motor_quadratic_k must be in [0, 1]";
  }
  if (!positive(v.motor_time_constant_s)) return "motor_time_constant_s must be finite and > 0";
  if (!positive(v.wing_area_m2) || !positive(v.wing_span_m)) {
    return "wing_area_m2 and wing_span_m must be finite and > 0";
  }
  if (!(std::isfinite(v.roll_damping_per_rad) && v.roll_damping_per_rad <= 0.0 &&
        std::isfinite(v.yaw_damping_per_rad) && v.yaw_damping_per_rad <= 0.0)) {
    return "roll_damping_per_rad and yaw_damping_per_rad must be finite and <= 0 (damping)";
  }
  if (!(thrust_to_weight(v.mass_kg, v.motor_max_thrust_n, kGravity_mps2) > 1.0)) {
    return "cannot hover: the four motors at full throttle (4 x motor_max_thrust_n) do not lift "
           "mass_kg x g";
  }
  return nullptr;
}

}  // namespace apflight::aero
