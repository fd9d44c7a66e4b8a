// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Full-envelope coefficients of a drawn tail-sitter wing (sitl/airframes/README.md, "Airframe
// family"): attached flow (linear lift about the zero-lift angle, parabolic induced drag)
// blended into a flat plate beyond the stall by a sigmoid of the given sharpness,
//   sigma = (1 + e^-M(a-a0-as) + e^M(a-a0+as)) / ((1 + e^-M(a-a0-as)) (1 + e^M(a-a0+as))),
//   C_L = (1 - sigma) a_L (a - a0)              + sigma C_D90 sin a cos a,
//   C_D = (1 - sigma) (C_D0 + C_L,att^2/(pi e A)) + sigma (C_D0 + C_D90 sin^2 a),
// and, in the body frame of the ma_bspline format (x thrust axis, z belly, alpha =
// atan2(v_z, v_x); at small positive alpha the lift points to -z):
//   C_x = C_L sin a - C_D cos a,   C_z = -C_L cos a - C_D sin a.
namespace apflight::airframe_family {

struct WingParams {
  double lift_slope_per_rad = 4.2;        // a_L, finite-wing C_L_alpha
  double zero_lift_angle_rad = 0.0;       // a0 (< 0: cambered)
  double stall_angle_rad = 0.26;          // as, from a0
  double stall_sharpness_per_rad = 30.0;  // M
  double zero_lift_drag = 0.03;           // C_D0
  double oswald_efficiency = 0.8;         // e
  double aspect_ratio = 4.8;              // A
  double flat_plate_normal = 1.3;         // C_D90, the plate's normal-force coefficient
};

// sigma in [0, 1]: 0 attached, 1 stalled.
double stall_blend(const WingParams& wing, double alpha_rad);
double lift_coefficient(const WingParams& wing, double alpha_rad);
double drag_coefficient(const WingParams& wing, double alpha_rad);
// Body-frame coefficients of the ma_bspline format.
double body_cx(const WingParams& wing, double alpha_rad);
double body_cz(const WingParams& wing, double alpha_rad);

// Helmbold's lift slope of a straight wing of aspect ratio A with section slope a0_per_rad:
// a0 A / (sqrt(A^2 + (a0/pi)^2) + a0/pi) (DATCOM 4.1.3.2 without sweep).
double helmbold_lift_slope(double aspect_ratio, double section_slope_per_rad);

// Hoerner's flat-plate normal-force coefficient at 90 deg: 1.17 for a square plate rising
// towards 1.98 for an infinite one (Fluid-Dynamic Drag, 1965, ch. 3).
double flat_plate_normal_coefficient(double aspect_ratio);

}  // namespace apflight::airframe_family
