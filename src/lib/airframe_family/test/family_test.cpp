// SPDX-License-Identifier: BSD-3-Clause
// The family: seeded and reproducible, every drawn value inside its stated range, every
// vehicle hovering with >= 30 % margin, and the written file flying the drawn wing.
#include "airframe_family/family.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "aero/air_angles.hpp"
#include "aero/airframe_loader.hpp"
#include "airframe_family/airframe_yaml.hpp"
#include "constants/constants.hpp"

namespace {

namespace af = apflight::airframe_family;
namespace aero = apflight::aero;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(AirframeFamily, SameSeedAndIndexSameAirframeWhateverTheCount) {
  const af::DrawnAirframe a = af::draw_airframe(1, 7);
  const af::DrawnAirframe b = af::draw_airframe(1, 7);
  EXPECT_EQ(a.wing.lift_slope_per_rad, b.wing.lift_slope_per_rad);
  EXPECT_EQ(a.vehicle.mass_kg, b.vehicle.mass_kg);
  EXPECT_NE(a.vehicle.mass_kg, af::draw_airframe(1, 8).vehicle.mass_kg);
  EXPECT_NE(a.vehicle.mass_kg, af::draw_airframe(2, 7).vehicle.mass_kg);
}

TEST(AirframeFamily, EveryDrawInsideTheStatedRangesAndHoversWithMargin) {
  const af::FamilyRanges r;
  double slope_lo = 1e9, slope_hi = 0.0, mass_lo = 1e9, mass_hi = 0.0;
  for (int i = 0; i < 500; ++i) {
    const af::DrawnAirframe d = af::draw_airframe(3, i);
    const auto& w = d.wing;
    slope_lo = std::min(slope_lo, w.lift_slope_per_rad);
    slope_hi = std::max(slope_hi, w.lift_slope_per_rad);
    mass_lo = std::min(mass_lo, d.vehicle.mass_kg);
    mass_hi = std::max(mass_hi, d.vehicle.mass_kg);
    EXPECT_GE(w.lift_slope_per_rad, 2.0);
    EXPECT_LE(w.lift_slope_per_rad, 6.0);
    EXPECT_GE(w.stall_angle_rad, 10.0 * kDeg - 1e-12);
    EXPECT_LE(w.stall_angle_rad, 20.0 * kDeg + 1e-12);
    EXPECT_GE(d.pitch_moment_fraction, 0.0);
    EXPECT_LE(d.pitch_moment_fraction, 1.0);
    EXPECT_EQ(aero::vehicle_description_error(d.vehicle), nullptr) << i;
    EXPECT_GE(aero::thrust_to_weight(d.vehicle.mass_kg, d.vehicle.motor_max_thrust_n,
                                     apflight::kGravity_mps2),
              1.3);
    EXPECT_LE(d.vehicle.motor_arm_y_m, 0.45 * d.vehicle.wing_span_m + 1e-12);
    EXPECT_EQ(aero::sideslip_params_error(d.sideslip), nullptr);
  }
  // The draws cover the ranges, not one corner of them.
  EXPECT_LT(slope_lo, 2.6);
  EXPECT_GT(slope_hi, 5.0);
  EXPECT_LT(mass_lo, r.mass_kg.lo + 0.1);
  EXPECT_GT(mass_hi, r.mass_kg.hi - 0.1);
}

TEST(AirframeFamily, WrittenFileFliesTheDrawnWing) {
  const af::DrawnAirframe d = af::draw_airframe(1, 0);
  const auto moment = [](double alpha) { return 0.05 * std::sin(2.0 * alpha); };
  const auto path = std::filesystem::temp_directory_path() / "apflight_family_test.yaml";
  std::ofstream(path) << af::airframe_yaml(d, moment);
  std::string error;
  const auto file = aero::load_airframe_file(path, &error);
  std::filesystem::remove(path);
  ASSERT_TRUE(file) << error;
  ASSERT_TRUE(file->vehicle);
  EXPECT_EQ(file->format, "ma_bspline");
  EXPECT_DOUBLE_EQ(file->vehicle->mass_kg, d.vehicle.mass_kg);
  const double q_s = 0.5 * af::kAirDensityKgPerM3 * 100.0 * d.vehicle.wing_area_m2;  // 10 m/s
  for (double a_deg = -180.0; a_deg <= 180.0; a_deg += 2.5) {
    const double a = a_deg * kDeg;
    const auto w = aero::wrench_at(*file->model, 10.0, a, 0.0);
    // Within 2 % of the wing's broadside force (the spline's smoothing at the stall break).
    const double tol = 0.02 * q_s * d.wing.flat_plate_normal;
    EXPECT_NEAR(w.force_b_n.x(), q_s * af::body_cx(d.wing, a), tol) << a_deg;
    EXPECT_NEAR(w.force_b_n.z(), q_s * af::body_cz(d.wing, a), tol) << a_deg;
    EXPECT_NEAR(w.moment_b_nm.y(), d.pitch_moment_fraction * moment(a) * 100.0, 0.01) << a_deg;
  }
}

TEST(AirframeFamily, SplineKnotsClampedAndFineAtTheStall) {
  const af::DrawnAirframe d = af::draw_airframe(1, 4);
  const auto knots = af::spline_knots(d.wing);
  ASSERT_GE(knots.size(), 8u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(knots[static_cast<std::size_t>(i)], -std::numbers::pi);
    EXPECT_EQ(knots[knots.size() - 1 - static_cast<std::size_t>(i)], std::numbers::pi);
  }
  double finest_near_stall = 1.0;
  for (std::size_t i = 4; i + 4 < knots.size(); ++i) {
    EXPECT_GT(knots[i + 1], knots[i]);
    if (std::abs(knots[i] - d.wing.zero_lift_angle_rad - d.wing.stall_angle_rad) < 2.0 * kDeg)
      finest_near_stall = std::min(finest_near_stall, knots[i + 1] - knots[i]);
  }
  EXPECT_LE(finest_near_stall, 0.5 * kDeg + 1e-12);
}

}  // namespace
