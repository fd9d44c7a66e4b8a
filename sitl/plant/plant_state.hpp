// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Plain state and output structs of the SITL plant.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>

#include "aero/aero_model.hpp"
#include "plant/plant_params.hpp"

namespace apflight::sitl {

// Attitude of a tail-sitter standing upright: x_B up (world -z), belly z_B toward heading_rad
// (the direction it flies after a forward transition), y_B to the right of that.
inline Eigen::Quaterniond upright_attitude(double heading_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ())) *
         Eigen::Quaterniond(
             Eigen::AngleAxisd(0.5 * 3.14159265358979323846, Eigen::Vector3d::UnitY()));
}

struct PlantState {
  double time_s = 0.0;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();  // centre of mass
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude_b_to_ned = upright_attitude(0.0);  // unit, R_B: body -> world
  Eigen::Vector3d body_rate_radps = Eigen::Vector3d::Zero();     // omega_B
  std::array<double, kNumMotors> motor_thrust_n{};               // actual thrusts (lagged)
};

struct PlantOutputs {
  double time_s = 0.0;
  Eigen::Vector3d specific_force_b_mps2 = Eigen::Vector3d::Zero();  // true, incl. ground reaction
  Eigen::Vector3d body_rate_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_ned_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d air_velocity_b_mps = Eigen::Vector3d::Zero();  // R_B^T (v - wind)
  aero::AirAngles air;           // V, alpha, beta (aero::air_angles: 0 below aero::kMinAirspeedMps)
  aero::AeroWrench aero_wrench;  // in B
  std::array<double, kNumMotors> motor_thrust_n{};
  bool ground_contact = false;
  std::uint32_t touchdown_count = 0;
  double touchdown_speed_mps = 0.0;           // |v| at the last touchdown (0 before any)
  double touchdown_vertical_speed_mps = 0.0;  // downward speed at the last touchdown
};

}  // namespace apflight::sitl
