// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One place that turns the VEH_* parameters into the configurations of the libraries that
// need the airframe's mass, inertia and motor layout (mixer, motor curve, controllers).
#include <Eigen/Core>

#include "motor/motor_curve.hpp"
#include "param/param.hpp"

namespace apflight::vehicle {

inline double mass_kg() {
  return param::get(param::Id::VEH_MASS);
}
inline Eigen::Vector3d inertia_diag_kgm2() {
  return {param::get(param::Id::VEH_IXX), param::get(param::Id::VEH_IYY),
          param::get(param::Id::VEH_IZZ)};
}
inline motor::MotorCurve motor_curve() {
  return {param::get(param::Id::VEH_MOT_MAX_N), param::get(param::Id::VEH_MOT_QUAD_K)};
}
inline double arm_y_m() {
  return param::get(param::Id::VEH_ARM_Y);
}
inline double arm_z_m() {
  return param::get(param::Id::VEH_ARM_Z);
}
inline double torque_coefficient_m() {
  return param::get(param::Id::VEH_CM);
}
inline double motor_time_constant_s() {
  return param::get(param::Id::VEH_MOT_TAU);
}
inline double idle_throttle() {
  return param::get(param::Id::VEH_IDLE_THR);
}
inline double idle_thrust_n() {
  return motor_curve().thrust_from_throttle(idle_throttle());
}

}  // namespace apflight::vehicle
