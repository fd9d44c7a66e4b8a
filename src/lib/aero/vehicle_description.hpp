// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The vehicle an airframe file describes besides its aerodynamics: mass, inertia, motors and
// wing reference geometry (the optional `vehicle` section of every airframe format;
// sitl/airframes/README.md). It is the simulated vehicle's truth, never the firmware's belief
// (VEH_* parameters).
#include <array>

namespace apflight::aero {

struct VehicleDescription {
  double mass_kg = 0.0;
  std::array<double, 3> inertia_kgm2{};     // diagonal: about x_B (thrust), y_B (span), z_B (belly)
  double motor_arm_y_m = 0.0;               // d_y of the thrust model
  double motor_arm_z_m = 0.0;               // d_z
  double motor_torque_coefficient_m = 0.0;  // c_M, drag torque per newton of thrust
  double motor_max_thrust_n = 0.0;          // one motor at full throttle
  double motor_quadratic_k = 0.0;           // quadratic share of the thrust curve, [0, 1]
  double motor_time_constant_s = 0.0;       // first-order thrust response
  double wing_area_m2 = 0.0;                // S, reference of the sideslip and damping terms
  double wing_span_m = 0.0;                 // b
  double roll_damping_per_rad = -0.45;      // C_lp (optional in the file)
  double yaw_damping_per_rad = -0.03;       // C_nr (optional in the file)
};

inline constexpr int kVehicleMotors = 4;

// Thrust of all motors at full throttle over the weight.
double thrust_to_weight(double mass_kg, double motor_max_thrust_n, double gravity_mps2);

// nullptr if physical, else the first problem (a static string): every value finite, mass,
// inertia, arms, thrust, time constant, area and span > 0, quadratic share in [0, 1], c_M >= 0,
// damping <= 0, the inertia diagonal a physical body's (each entry at most the sum of the other
// two), and motors that can lift the vehicle (thrust_to_weight > 1 at standard gravity).
const char* vehicle_description_error(const VehicleDescription& vehicle);

}  // namespace apflight::aero
