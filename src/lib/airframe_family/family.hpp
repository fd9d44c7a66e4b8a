// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A seeded family of physically consistent quadrotor tail-sitters (sitl/airframes/README.md,
// "Airframe family"): each airframe is drawn from its own stream of (seed, index), so airframe
// i of seed s is the same whatever the count. The ranges are stated in FamilyRanges.
#include <array>
#include <cstdint>

#include "aero/sideslip_model.hpp"
#include "aero/vehicle_description.hpp"
#include "airframe_family/wing_coefficients.hpp"
#include "constants/constants.hpp"

namespace apflight::airframe_family {

struct Range {
  double lo = 0.0;
  double hi = 0.0;
};

// Uniform unless noted. Reference: the bundled 2.0 kg, 1.10 m, 0.25 m^2 vehicle.
struct FamilyRanges {
  Range mass_kg{1.5, 3.0};
  Range wing_loading_n_per_m2{55.0, 100.0};  // W / S (reference 78)
  Range aspect_ratio{1.5, 12.0};             // log-uniform; with the section slope: a_L 2 .. 5.8
  Range section_lift_slope_per_rad{5.65, 6.91};  // 2 pi -10 % .. +10 % (thin aerofoil theory)
  Range zero_lift_angle_deg{-4.0, 0.0};
  Range stall_angle_deg{10.0, 20.0};
  Range stall_sharpness_per_rad{10.0, 50.0};  // sigmoid rate: gentle (10) .. abrupt (50)
  Range zero_lift_drag{0.02, 0.05};
  Range oswald_efficiency{0.7, 0.9};
  Range pitch_moment_fraction{0.0, 1.0};  // of lyu_global's q Cm at the same alpha and speed
  Range thrust_to_weight{1.6, 2.6};       // >= 1.3: the 30 % hover margin, with room
  Range motor_quadratic_k{0.5, 0.85};
  Range motor_torque_coefficient_m{0.012, 0.020};
  Range motor_arm_y_m{0.15, 0.30};  // and at most 0.45 b (the motors sit on the wing)
  Range motor_arm_z_m{0.25, 0.35};
  Range side_force_slope_per_rad{-0.55, -0.25};  // C_Y_beta (fins and body)
  Range side_force_broadside{0.15, 0.30};        // C_Y_90
  Range yaw_moment_slope_per_rad{0.015, 0.045};  // C_n_beta (weathercock stable)
  Range yaw_moment_broadside{0.006, 0.018};      // C_n_90
  Range roll_centre_shift{0.04, 0.11};           // k_l (dihedral effect)
};

inline constexpr double kReferenceMassKg = 2.0;
inline constexpr double kReferenceSpanM = 1.10;
inline constexpr double kReferenceAreaM2 = 0.25;
inline constexpr std::array<double, 3> kReferenceInertiaKgm2{0.01715066, 0.01818037, 0.01987597};
inline constexpr double kReferenceMotorThrustN = 12.0;
inline constexpr double kReferenceMotorTauS = 0.076;
inline constexpr double kAirDensityKgPerM3 = 1.225;

struct DrawnAirframe {
  uint64_t seed = 0;
  int index = 0;
  WingParams wing;
  double section_lift_slope_per_rad = 0.0;
  double pitch_moment_fraction = 0.0;
  aero::VehicleDescription vehicle;
  aero::SideslipParams sideslip;  // reference area and span are the wing's
};

DrawnAirframe draw_airframe(uint64_t seed, int index, const FamilyRanges& ranges = {});

}  // namespace apflight::airframe_family
