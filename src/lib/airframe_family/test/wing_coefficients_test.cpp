// SPDX-License-Identifier: BSD-3-Clause
// The drawn wing's physics: linear lift before the stall, a lift break at the stall angle, the
// flat plate beyond, drag polar and body-frame signs of the ma_bspline format.
#include "airframe_family/wing_coefficients.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using namespace apflight::airframe_family;
constexpr double kDeg = std::numbers::pi / 180.0;

WingParams wing() {
  WingParams w;
  w.lift_slope_per_rad = 4.0;
  w.zero_lift_angle_rad = -2.0 * kDeg;
  w.stall_angle_rad = 15.0 * kDeg;
  w.stall_sharpness_per_rad = 40.0;
  w.zero_lift_drag = 0.03;
  w.oswald_efficiency = 0.8;
  w.aspect_ratio = 5.0;
  w.flat_plate_normal = 1.3;
  return w;
}

TEST(WingCoefficients, LinearLiftAndInducedDragBeforeTheStall) {
  const WingParams w = wing();
  EXPECT_NEAR(lift_coefficient(w, -2.0 * kDeg), 0.0, 1e-5);
  // Up to 6 deg from zero lift (9 deg before the stall) within 0.5 % of the line.
  for (double a_deg : {-1.0, 2.0, 4.0}) {
    const double a = a_deg * kDeg;
    const double cl = 4.0 * (a + 2.0 * kDeg);
    EXPECT_NEAR(lift_coefficient(w, a), cl, 5e-3 * std::abs(cl)) << a_deg;
    EXPECT_NEAR(drag_coefficient(w, a), 0.03 + cl * cl / (std::numbers::pi * 0.8 * 5.0), 1e-3);
  }
}

TEST(WingCoefficients, LiftBreaksAtTheStallAndBecomesAFlatPlate) {
  const WingParams w = wing();
  // Past the stall the lift falls: 25 deg from zero lift it is below 30 % of the line's.
  EXPECT_GT(lift_coefficient(w, 11.0 * kDeg), lift_coefficient(w, 18.0 * kDeg));
  EXPECT_LT(lift_coefficient(w, 23.0 * kDeg), 0.3 * 4.0 * 25.0 * kDeg);
  EXPECT_NEAR(stall_blend(w, 13.0 * kDeg), 0.5, 1e-9);  // the break is at a0 + as
  // Flat plate: no lift and full normal-force drag broadside, lift back to zero at 180 deg.
  EXPECT_NEAR(lift_coefficient(w, 90.0 * kDeg), 0.0, 1e-9);
  EXPECT_NEAR(drag_coefficient(w, 90.0 * kDeg), 0.03 + 1.3, 1e-9);
  EXPECT_NEAR(lift_coefficient(w, 135.0 * kDeg), -0.65, 1e-9);
  EXPECT_NEAR(lift_coefficient(w, -45.0 * kDeg), -0.65, 1e-7);
  // A gentler stall spreads the break: less lift 5 deg before it, more 7 deg after it.
  WingParams gentle = w;
  gentle.stall_sharpness_per_rad = 10.0;
  EXPECT_LT(lift_coefficient(gentle, 8.0 * kDeg), lift_coefficient(w, 8.0 * kDeg) - 0.1);
  EXPECT_GT(lift_coefficient(gentle, 20.0 * kDeg), lift_coefficient(w, 20.0 * kDeg) + 0.1);
}

TEST(WingCoefficients, BodyFrameSigns) {
  const WingParams w = wing();
  // Small positive alpha: lift towards -z_B, drag mostly along -x_B.
  EXPECT_LT(body_cz(w, 5.0 * kDeg), -0.4);
  EXPECT_LT(body_cx(w, 0.0), 0.0);
  // Moving belly first (alpha 90 deg): the plate's drag opposes the motion, C_z = -C_D.
  EXPECT_NEAR(body_cz(w, 90.0 * kDeg), -(0.03 + 1.3), 1e-9);
  // The force rotated back to the wind axes is (-C_D, -C_L).
  for (double a_deg : {-120.0, -30.0, 7.0, 25.0, 60.0, 170.0}) {
    const double a = a_deg * kDeg;
    const double drag = -(body_cx(w, a) * std::cos(a) + body_cz(w, a) * std::sin(a));
    const double lift = body_cx(w, a) * std::sin(a) - body_cz(w, a) * std::cos(a);
    EXPECT_NEAR(drag, drag_coefficient(w, a), 1e-12) << a_deg;
    EXPECT_NEAR(lift, lift_coefficient(w, a), 1e-12) << a_deg;
  }
}

TEST(WingCoefficients, HelmboldAndHoerner) {
  // The bundled vehicle: A = 4.84 with 2 pi gives 4.2 /rad (sitl/airframes/README.md).
  EXPECT_NEAR(helmbold_lift_slope(4.84, 2.0 * std::numbers::pi), 4.2, 0.01);
  EXPECT_LT(helmbold_lift_slope(100.0, 2.0 * std::numbers::pi), 2.0 * std::numbers::pi);
  EXPECT_NEAR(helmbold_lift_slope(0.01, 2.0 * std::numbers::pi), std::numbers::pi / 2.0 * 0.01,
              1e-4);  // slender wing: pi A / 2
  EXPECT_NEAR(flat_plate_normal_coefficient(0.0), 1.17, 1e-12);
  EXPECT_LT(flat_plate_normal_coefficient(1e6), 1.98);
}

}  // namespace
