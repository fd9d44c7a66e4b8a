// SPDX-License-Identifier: BSD-3-Clause
// Ground plane z = 0: touchdown without penetration or bounce, rest, friction, lift-off.
#include <gtest/gtest.h>

#include <cmath>

#include "constants/constants.hpp"
#include "plant/plant.hpp"
#include "test_aero_models.hpp"

namespace apflight::sitl {
namespace {
constexpr double kDt = 0.0005;

TEST(PlantContact, DropFromOneMetreComesToRestAndStays) {
  Plant plant(PlantParams{}, nullptr);
  PlantState s0;
  s0.position_ned_m = Eigen::Vector3d(1.0, 2.0, -1.0);
  ASSERT_TRUE(plant.reset(s0));
  EXPECT_FALSE(plant.ground_contact());
  double max_z = -1.0;
  for (int k = 0; k < 2000; ++k) {  // 1 s: touchdown at 0.4516 s
    ASSERT_TRUE(plant.step(kDt)) << plant.error();
    max_z = std::max(max_z, plant.state().position_ned_m.z());
  }
  const PlantOutputs out = plant.outputs();
  EXPECT_TRUE(plant.ground_contact());
  EXPECT_EQ(out.touchdown_count, 1u);
  EXPECT_NEAR(out.touchdown_vertical_speed_mps, std::sqrt(2.0 * kGravity_mps2 * 1.0), 1e-5);
  EXPECT_NEAR(out.touchdown_speed_mps, std::sqrt(2.0 * kGravity_mps2 * 1.0), 1e-5);
  const Eigen::Vector3d rest = plant.state().position_ned_m;
  EXPECT_NEAR(rest.z(), 0.0, 1e-9);
  for (int k = 0; k < 20000; ++k) {  // 10 s at rest
    ASSERT_TRUE(plant.step(kDt)) << plant.error();
    max_z = std::max(max_z, plant.state().position_ned_m.z());
    ASSERT_TRUE(plant.ground_contact());
  }
  EXPECT_LT(max_z, 1e-6);  // no penetration (touchdown located by root finding)
  EXPECT_LT((plant.state().position_ned_m - rest).norm(), 1e-9);
  EXPECT_LT(plant.state().velocity_ned_mps.norm(), 1e-12);
  EXPECT_EQ(plant.outputs().touchdown_count, 1u);  // no bounce
  EXPECT_NEAR((rest.head<2>() - Eigen::Vector2d(1.0, 2.0)).norm(), 0.0, 1e-12);
  // At rest upright the accelerometer reads +g along the thrust axis (the ground reaction).
  EXPECT_NEAR(plant.outputs().specific_force_b_mps2.x(), kGravity_mps2, 1e-9);
  EXPECT_NEAR(plant.outputs().specific_force_b_mps2.tail<2>().norm(), 0.0, 1e-9);
}

TEST(PlantContact, FastImpactDoesNotBounceOrPenetrate) {
  PlantParams p;
  p.ground.contact_height_m = 0.15;  // CoM 15 cm above the tail
  Plant plant(p, nullptr);
  PlantState s0;
  s0.position_ned_m = Eigen::Vector3d(0.0, 0.0, -20.0);
  s0.velocity_ned_mps = Eigen::Vector3d(0.0, 0.0, 30.0);
  ASSERT_TRUE(plant.reset(s0));
  for (int k = 0; k < 6000; ++k) {
    ASSERT_TRUE(plant.step(kDt));
    ASSERT_LE(plant.state().position_ned_m.z(), -0.15 + 1e-6);
  }
  EXPECT_EQ(plant.outputs().touchdown_count, 1u);
  EXPECT_NEAR(plant.state().position_ned_m.z(), -0.15, 1e-9);
  const double v_impact = std::sqrt(30.0 * 30.0 + 2.0 * kGravity_mps2 * (20.0 - 0.15));
  EXPECT_NEAR(plant.outputs().touchdown_vertical_speed_mps, v_impact, 1e-4);
}

TEST(PlantContact, CoulombFrictionStopsSliding) {
  PlantParams p;
  Plant plant(p, nullptr);
  PlantState s0;
  s0.velocity_ned_mps = Eigen::Vector3d(2.0, 0.0, 0.0);  // on the ground, sliding north
  ASSERT_TRUE(plant.reset(s0));
  EXPECT_TRUE(plant.ground_contact());
  for (int k = 0; k < 4000; ++k) ASSERT_TRUE(plant.step(kDt));
  const double mu_g = p.ground.friction_coefficient * kGravity_mps2;
  // Constant deceleration mu g: stops after v^2 / (2 mu g).
  EXPECT_NEAR(plant.state().position_ned_m.x(), 2.0 * 2.0 / (2.0 * mu_g), 2e-3);
  EXPECT_EQ(plant.state().velocity_ned_mps.norm(), 0.0);
}

// Resting in a 5.7 m/s wind on the belly (aero force 4.7 m/s^2 < mu g): static friction holds the
// vehicle, and the accelerometer reads exactly the ground reaction, -g rotated into the body.
// Without static friction it read |f| = 10.9 m/s^2 and tilted by 25 deg: the EKF never aligned.
TEST(PlantContact, StaticFrictionHoldsTheVehicleInWind) {
  PlantParams p;
  test::PhiTestAero aero;
  Plant plant(p, &aero);
  PlantState s0;  // upright, heading north: belly (z_B) points north
  ASSERT_TRUE(plant.reset(s0));
  ASSERT_TRUE(plant.set_wind_ned(Eigen::Vector3d(-5.7, 0.0, 0.0)));
  for (int k = 0; k < 2000; ++k) ASSERT_TRUE(plant.step(kDt));
  ASSERT_TRUE(plant.ground_contact());
  const PlantOutputs& o = plant.outputs();
  EXPECT_GT(o.aero_wrench.force_b_n.norm() / p.mass_kg, 4.0);
  EXPECT_EQ(plant.state().position_ned_m, s0.position_ned_m);
  EXPECT_EQ(plant.state().velocity_ned_mps.norm(), 0.0);
  const Eigen::Vector3d reaction_b =
      plant.state().attitude_b_to_ned.conjugate() * Eigen::Vector3d(0.0, 0.0, -kGravity_mps2);
  EXPECT_LT((o.specific_force_b_mps2 - reaction_b).norm(), 1e-9);
}

// Beyond mu N (12 m/s on the belly: 21 m/s^2 of aero force) the vehicle slides downwind.
TEST(PlantContact, WindAboveTheFrictionLimitSlidesTheVehicle) {
  PlantParams p;
  test::PhiTestAero aero;
  Plant plant(p, &aero);
  ASSERT_TRUE(plant.reset(PlantState{}));
  ASSERT_TRUE(plant.set_wind_ned(Eigen::Vector3d(-12.0, 0.0, 0.0)));
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(plant.step(kDt));
  ASSERT_TRUE(plant.ground_contact());
  EXPECT_LT(plant.state().velocity_ned_mps.x(), -0.5);
  EXPECT_LT(plant.state().position_ned_m.x(), -0.05);
}

TEST(PlantContact, GroundHoldsAttitudeAndDampsRates) {
  Plant plant(PlantParams{}, nullptr);
  PlantState s0;
  s0.body_rate_radps = Eigen::Vector3d(1.0, 0.0, 0.0);  // spinning about the vertical thrust axis
  ASSERT_TRUE(plant.reset(s0));
  for (int k = 0; k < 2000; ++k) ASSERT_TRUE(plant.step(kDt));
  EXPECT_LT(plant.state().body_rate_radps.norm(), 1e-6);
  // Yaw by integral of exp(-t/tau): tau * 1 rad/s = 0.05 rad.
  EXPECT_NEAR(plant.state().attitude_b_to_ned.angularDistance(s0.attitude_b_to_ned), 0.05, 1e-4);
}

TEST(PlantContact, TakeOffThenLandAgain) {
  PlantParams p;
  Plant plant(p, nullptr);
  ASSERT_TRUE(plant.reset(PlantState{}));
  const double weight_share = p.mass_kg * kGravity_mps2 / 4.0;
  const double u_climb = p.motor_curve.throttle_from_thrust(1.3 * weight_share);
  const double u_sink = p.motor_curve.throttle_from_thrust(0.8 * weight_share);
  // Thrust below weight: stays on the ground although the motors spin up.
  const double u_idle = p.motor_curve.throttle_from_thrust(0.9 * weight_share);
  plant.set_motor_throttle({u_idle, u_idle, u_idle, u_idle});
  for (int k = 0; k < 2000; ++k) ASSERT_TRUE(plant.step(kDt));
  EXPECT_TRUE(plant.ground_contact());
  EXPECT_EQ(plant.state().position_ned_m.z(), 0.0);
  plant.set_motor_throttle({u_climb, u_climb, u_climb, u_climb});
  for (int k = 0; k < 4000; ++k) ASSERT_TRUE(plant.step(kDt));
  EXPECT_FALSE(plant.ground_contact());
  EXPECT_LT(plant.state().position_ned_m.z(), -1.0);
  EXPECT_LT(plant.state().velocity_ned_mps.z(), -1.0);
  plant.set_motor_throttle({u_sink, u_sink, u_sink, u_sink});
  int steps = 0;
  while (!plant.ground_contact() && steps < 40000) {
    ASSERT_TRUE(plant.step(kDt));
    ASSERT_LE(plant.state().position_ned_m.z(), 1e-6);
    ++steps;
  }
  ASSERT_TRUE(plant.ground_contact());
  EXPECT_EQ(plant.outputs().touchdown_count, 1u);
  EXPECT_GT(plant.outputs().touchdown_vertical_speed_mps, 0.5);
  for (int k = 0; k < 2000; ++k) ASSERT_TRUE(plant.step(kDt));
  EXPECT_TRUE(plant.ground_contact());
  EXPECT_EQ(plant.state().velocity_ned_mps.norm(), 0.0);
}

// Resting with the thrust just above the weight while the motors spin down (the end of a
// landing): the vehicle lifts off at the step start, and the thrust falls below the weight
// within the same step, so it touches down again mid-step. The contact decided at that
// touchdown must use the thrust at that instant: with the step-start thrust it lifted off again
// at once and touched down again, 6-7 times; and a vehicle lifting off from exactly the ground
// plane made touchdown roots of the integrator's rounding noise, nanoseconds apart, until the
// step failed (the root-event limit; seen landing cascaded-pid on ma_bspline).
TEST(PlantContact, MotorsSpinningDownThroughTheWeightWithinAStep) {
  PlantParams p;
  Plant plant(p, nullptr);
  const double weight_share = p.mass_kg * kGravity_mps2 / 4.0;
  for (double excess : {1e-6, 1e-4, 1e-3, 1e-2}) {
    PlantState s0;
    s0.motor_thrust_n.fill(weight_share * (1.0 + excess));
    ASSERT_TRUE(plant.reset(s0));
    ASSERT_FALSE(plant.ground_contact()) << excess;  // net force up: no contact at the start
    plant.set_motor_throttle({0.0, 0.0, 0.0, 0.0});
    for (int k = 0; k < 100; ++k)
      ASSERT_TRUE(plant.step(1.25e-3)) << excess << ": " << plant.error();
    EXPECT_TRUE(plant.ground_contact()) << excess;
    EXPECT_EQ(plant.outputs().touchdown_count, 1u) << excess;  // 6-7 with the step-start thrust
    EXPECT_LT(plant.state().position_ned_m.z(), 1e-9);
    EXPECT_GT(plant.state().position_ned_m.z(), -1e-6) << excess;
  }
}

}  // namespace
}  // namespace apflight::sitl
