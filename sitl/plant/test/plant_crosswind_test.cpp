// SPDX-License-Identifier: BSD-3-Clause
// Crosswind along the wing: the airflow of a hovering tail-sitter with the wind on its span,
// where alpha is undefined. With the lyu_global airframe (real model, real CVODE).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <string>

#include "aero/airframe_loader.hpp"
#include "plant/continuous_aero.hpp"
#include "plant/plant.hpp"

namespace apflight::sitl {
namespace {

std::unique_ptr<aero::AeroModel> lyu_global() {
  std::string error;
  auto model = aero::load_airframe("lyu_global", aero::default_airframe_dir(), &error);
  EXPECT_NE(model, nullptr) << error;
  return model;
}

double wrench_distance(const aero::AeroWrench& a, const aero::AeroWrench& b) {
  return std::max((a.force_b_n - b.force_b_n).norm(), (a.moment_b_nm - b.moment_b_nm).norm());
}

// Around the span axis the raw model's wrench depends on the direction of the (vanishing) x-z
// airflow, the continuous one does not; outside the cone both are the same.
TEST(PlantCrosswind, WrenchIsContinuousAcrossTheSpanAxis) {
  const auto model = lyu_global();
  ASSERT_NE(model, nullptr);
  const double cone = PlantParams{}.aero_span_cone_half_angle_rad;
  for (double v_y : {-4.0, 6.0}) {
    const aero::AeroWrench on_axis = continuous_wrench(*model, Eigen::Vector3d(0, v_y, 0), cone);
    double raw_spread = 0.0;
    for (int k = 0; k < 16; ++k) {
      const double direction = 2.0 * std::numbers::pi * k / 16;
      const Eigen::Vector3d v(1e-6 * std::cos(direction), v_y, 1e-6 * std::sin(direction));
      EXPECT_LT(wrench_distance(continuous_wrench(*model, v, cone), on_axis), 1e-6) << k;
      raw_spread = std::max(raw_spread, wrench_distance(model->wrench(v), on_axis));
    }
    EXPECT_GT(raw_spread, 0.3) << "the raw model is no longer discontinuous here";
  }
  // Just outside the cone (and anywhere else) the model itself.
  const double outside = cone * 1.001;
  const Eigen::Vector3d v =
      5.0 * Eigen::Vector3d(std::sin(outside) * std::cos(0.7), std::cos(outside),
                            std::sin(outside) * std::sin(0.7));
  EXPECT_EQ(wrench_distance(continuous_wrench(*model, v, cone), model->wrench(v)), 0.0);
  const Eigen::Vector3d cruise(12.0, 0.5, 1.0);
  EXPECT_EQ(wrench_distance(continuous_wrench(*model, cruise, cone), model->wrench(cruise)), 0.0);
}

// Inside the cone the blend is smooth: a bounded slope between neighbouring air velocities, in
// polar angle (from the span axis) and around it (the raw model's slope there grows as 1/polar).
TEST(PlantCrosswind, WrenchIsLipschitzAroundTheSpanAxis) {
  const auto model = lyu_global();
  ASSERT_NE(model, nullptr);
  const double cone = PlantParams{}.aero_span_cone_half_angle_rad;
  const double speed = 5.0, d_polar = 5e-4, d_direction = 2.0 * std::numbers::pi / 128;
  auto v_at = [speed](double polar, double direction) {
    return Eigen::Vector3d(speed * std::sin(polar) * std::cos(direction), speed * std::cos(polar),
                           speed * std::sin(polar) * std::sin(direction));
  };
  double max_slope = 0.0;  // N or N m per (m/s) of air-velocity change
  for (double polar = 1e-4; polar < 0.15; polar += d_polar) {
    for (double direction = 0.0; direction < 2.0 * std::numbers::pi; direction += d_direction) {
      const Eigen::Vector3d v = v_at(polar, direction);
      const aero::AeroWrench w = continuous_wrench(*model, v, cone);
      for (const Eigen::Vector3d& u :
           {v_at(polar + d_polar, direction), v_at(polar, direction + d_direction)}) {
        max_slope = std::max(
            max_slope, wrench_distance(w, continuous_wrench(*model, u, cone)) / (u - v).norm());
      }
    }
  }
  EXPECT_LT(max_slope, 15.0);  // measured 6.7 (the raw model: 2800)
}

// The state 4 ms after lift-off in a 4 m/s crosswind, seen in `apflight-sitl --wind 0,4,0`:
// hover attitude, wing along the wind, small rates turning the x-z airflow around the span axis.
// Without the continuous wrench CVODE ends in mxstep ("CVode: mxstep steps taken").
TEST(PlantCrosswind, LiftOffWithTheWindAlongTheWingIntegrates) {
  const auto model = lyu_global();
  ASSERT_NE(model, nullptr);
  PlantParams params;
  Plant plant(params, model.get());
  ASSERT_TRUE(plant.ok()) << plant.error();
  PlantState s;
  s.position_ned_m = Eigen::Vector3d(4e-6, 2.6e-4, -1e-3);
  s.velocity_ned_mps = Eigen::Vector3d(1.3e-5, 8e-3, -7e-4);
  s.attitude_b_to_ned = Eigen::Quaterniond(0.707078, 5.96e-5, 0.707135, 6.19e-5).normalized();
  s.body_rate_radps = Eigen::Vector3d(-1.8e-3, 0.043, 0.092);
  s.motor_thrust_n = {4.6, 4.5, 6.0, 5.3};
  ASSERT_TRUE(plant.reset(s));
  const motor::MotorCurve& curve = params.motor_curve;
  plant.set_motor_throttle({curve.throttle_from_thrust(7.9), curve.throttle_from_thrust(8.2),
                            curve.throttle_from_thrust(10.3), curve.throttle_from_thrust(8.9)});
  ASSERT_TRUE(plant.set_wind_ned(Eigen::Vector3d(0.0, 4.0, 0.0)));
  for (int i = 0; i < 80; ++i) {  // 0.1 s at 800 Hz
    ASSERT_TRUE(plant.step(1.25e-3)) << "step " << i << ": " << plant.error();
  }
  EXPECT_FALSE(plant.ground_contact());
  // A handful of CVODE steps per physics step, not a crawl towards mxstep.
  EXPECT_LT(plant.stats().internal_steps, 80 * 20);
}

}  // namespace
}  // namespace apflight::sitl
