// SPDX-License-Identifier: BSD-3-Clause
// Plant physics against analytic results: free fall, torque-free rigid body, hover trim, motor
// lag, thrust geometry from the motor positions, rotor gyroscopic moment.
#include <gtest/gtest.h>

#include <cmath>

#include "constants/constants.hpp"
#include "plant/plant.hpp"
#include "test_aero_models.hpp"

namespace apflight::sitl {
namespace {

PlantState airborne_state(double altitude_m) {
  PlantState s;
  s.position_ned_m = Eigen::Vector3d(0.0, 0.0, -altitude_m);
  return s;
}

TEST(PlantPhysics, FreeFallMatchesAnalytic) {
  Plant plant(PlantParams{}, nullptr);
  ASSERT_TRUE(plant.ok()) << plant.error();
  ASSERT_TRUE(plant.reset(airborne_state(1000.0)));
  const double dt = 0.0005;
  for (int k = 1; k <= 6000; ++k) {
    ASSERT_TRUE(plant.step(dt)) << plant.error();
    if (k % 500 == 0) {
      const double t = k * dt;
      const PlantState& s = plant.state();
      EXPECT_NEAR(s.time_s, t, 1e-12);
      EXPECT_NEAR(s.position_ned_m.z(), -1000.0 + 0.5 * kGravity_mps2 * t * t, 1e-7) << "t=" << t;
      EXPECT_NEAR(s.velocity_ned_mps.z(), kGravity_mps2 * t, 1e-9) << "t=" << t;
      EXPECT_NEAR(s.position_ned_m.head<2>().norm(), 0.0, 1e-12);
      // An accelerometer in free fall reads zero.
      EXPECT_NEAR(plant.outputs().specific_force_b_mps2.norm(), 0.0, 1e-9);
    }
  }
  EXPECT_FALSE(plant.ground_contact());
}

TEST(PlantPhysics, TorqueFreeBodyConservesMomentumAndEnergy) {
  PlantParams p;
  p.gravity_mps2 = 0.0;
  Plant plant(p, nullptr);
  PlantState s0 = airborne_state(100.0);
  s0.attitude_b_to_ned = Eigen::Quaterniond(0.3, -0.5, 0.7, 0.2).normalized();
  s0.body_rate_radps = Eigen::Vector3d(3.0, -2.0, 5.0);  // not about a principal axis
  ASSERT_TRUE(plant.reset(s0));
  const Eigen::Matrix3d& J = p.inertia_kgm2;
  auto momentum_world = [&](const PlantState& s) {
    return Eigen::Vector3d(s.attitude_b_to_ned.toRotationMatrix() * (J * s.body_rate_radps));
  };
  auto energy = [&](const PlantState& s) {
    return 0.5 * s.body_rate_radps.dot(J * s.body_rate_radps);
  };
  const Eigen::Vector3d l0 = momentum_world(plant.state());
  const double e0 = energy(plant.state());
  double max_omega_change = 0.0;
  for (int k = 0; k < 20000; ++k) {  // 10 s
    ASSERT_TRUE(plant.step(0.0005)) << plant.error();
    max_omega_change =
        std::max(max_omega_change, (plant.state().body_rate_radps - s0.body_rate_radps).norm());
  }
  EXPECT_LT((momentum_world(plant.state()) - l0).norm() / l0.norm(), 1e-6);
  EXPECT_LT(std::abs(energy(plant.state()) - e0) / e0, 1e-6);
  // The body rates do precess (the test would be vacuous for a principal-axis spin).
  EXPECT_GT(max_omega_change, 0.5);
  EXPECT_NEAR(plant.state().attitude_b_to_ned.norm(), 1.0, 1e-12);
  EXPECT_LT((plant.state().position_ned_m - s0.position_ned_m).norm(), 1e-12);
}

TEST(PlantPhysics, HoverTrimHoldsPosition) {
  PlantParams p;
  Plant plant(p, nullptr);
  PlantState s0 = airborne_state(10.0);
  s0.attitude_b_to_ned = upright_attitude(0.7);
  const double f_hover = p.mass_kg * p.gravity_mps2 / 4.0;
  s0.motor_thrust_n = {f_hover, f_hover, f_hover, f_hover};
  ASSERT_TRUE(plant.reset(s0));
  const double u = p.motor_curve.throttle_from_thrust(f_hover);
  for (int k = 0; k < 20000; ++k) {
    plant.set_motor_throttle({u, u, u, u});
    ASSERT_TRUE(plant.step(0.0005)) << plant.error();
  }
  EXPECT_LT((plant.state().position_ned_m - s0.position_ned_m).norm(), 1e-3);
  EXPECT_LT(plant.state().attitude_b_to_ned.angularDistance(s0.attitude_b_to_ned), 1e-6);
  // Hovering, the accelerometer reads +g along the thrust axis.
  EXPECT_NEAR(plant.outputs().specific_force_b_mps2.x(), kGravity_mps2, 1e-6);
  // x_B points up.
  EXPECT_NEAR((plant.state().attitude_b_to_ned * Eigen::Vector3d::UnitX()).z(), -1.0, 1e-12);
}

TEST(PlantPhysics, MotorFirstOrderResponse) {
  PlantParams p;
  p.gravity_mps2 = 0.0;
  Plant plant(p, nullptr);
  ASSERT_TRUE(plant.reset(airborne_state(100.0)));
  const double target = 4.0;
  const double u = p.motor_curve.throttle_from_thrust(target);
  ASSERT_TRUE(plant.set_motor_efficiency({1.0, 1.0, 0.5, 1.0}));
  plant.set_motor_throttle({u, u, u, u});
  const double dt = 0.0005;
  const double tau = p.motor_time_constant_s;
  for (int k = 1; k <= 1000; ++k) {
    ASSERT_TRUE(plant.step(dt));
    const double t = k * dt;
    const double expected = target * (1.0 - std::exp(-t / tau));
    EXPECT_NEAR(plant.state().motor_thrust_n[0], expected, 1e-6) << "t=" << t;
    EXPECT_NEAR(plant.state().motor_thrust_n[2], 0.5 * expected, 1e-6) << "t=" << t;
  }
  // One time constant: 63.2 %.
  Plant plant2(p, nullptr);
  plant2.reset(airborne_state(100.0));
  plant2.set_motor_throttle({u, u, u, u});
  for (int k = 0; k < 152; ++k) plant2.step(0.0005);  // 0.076 s
  EXPECT_NEAR(plant2.state().motor_thrust_n[1] / target, 1.0 - std::exp(-1.0), 1e-6);
}

// Motor i at r_i = (0, y_i, z_i) in B with thrust f_i along +x_B; drag torque about +x_B is
// +c_M f_i for motors 1, 2 and -c_M f_i for motors 3, 4.
TEST(PlantPhysics, ThrustForceAndMomentFromMotorPositions) {
  PlantParams p;
  p.gravity_mps2 = 0.0;
  p.inertia_kgm2 << 0.017, 0.001, -0.0005, 0.001, 0.018, 0.0007, -0.0005, 0.0007, 0.02;
  Plant plant(p, nullptr);
  const std::array<double, 4> f = {1.0, 2.5, 3.0, 4.5};
  PlantState s0 = airborne_state(100.0);
  s0.attitude_b_to_ned = Eigen::Quaterniond::Identity();
  s0.motor_thrust_n = f;
  ASSERT_TRUE(plant.reset(s0));
  std::array<double, 4> u{};
  for (int i = 0; i < 4; ++i) u[i] = p.motor_curve.throttle_from_thrust(f[i]);
  plant.set_motor_throttle(u);

  const double dy = p.geometry.arm_y_m, dz = p.geometry.arm_z_m,
               cm = p.geometry.torque_coefficient_m;
  const Eigen::Vector3d r[4] = {{0, dy, dz}, {0, dy, -dz}, {0, -dy, dz}, {0, -dy, -dz}};
  const double drag_sign[4] = {1.0, -1.0, -1.0,
                               1.0};  // diagonal pairs spin alike (see thrust_mixing.hpp)
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double force = 0.0;
  for (int i = 0; i < 4; ++i) {
    moment +=
        r[i].cross(Eigen::Vector3d(f[i], 0, 0)) + Eigen::Vector3d(drag_sign[i] * cm * f[i], 0, 0);
    force += f[i];
  }
  EXPECT_NEAR(plant.outputs().specific_force_b_mps2.x(), force / p.mass_kg, 1e-9);
  EXPECT_NEAR(plant.outputs().specific_force_b_mps2.tail<2>().norm(), 0.0, 1e-12);

  const double h = 1e-4;
  ASSERT_TRUE(plant.step(h));
  const Eigen::Vector3d alpha_expected = p.inertia_kgm2.inverse() * moment;
  const Eigen::Vector3d alpha_measured = plant.state().body_rate_radps / h;
  EXPECT_LT((alpha_measured - alpha_expected).norm(), 1e-4 * alpha_expected.norm())
      << alpha_measured.transpose() << " vs " << alpha_expected.transpose();
}

TEST(PlantPhysics, RotorGyroscopicMoment) {
  PlantParams p;
  p.gravity_mps2 = 0.0;
  p.rotor_gyro.enabled = true;
  p.geometry.arm_y_m = p.geometry.arm_z_m = p.geometry.torque_coefficient_m = 0.0;  // isolate
  Plant plant(p, nullptr);
  const std::array<double, 4> f = {2.0, 6.0, 6.0, 2.0};  // net rotor momentum along +x_B
  PlantState s0 = airborne_state(100.0);
  s0.motor_thrust_n = f;
  s0.body_rate_radps = Eigen::Vector3d(0.0, 1.0, 0.0);
  ASSERT_TRUE(plant.reset(s0));
  std::array<double, 4> u{};
  for (int i = 0; i < 4; ++i) u[i] = p.motor_curve.throttle_from_thrust(f[i]);
  plant.set_motor_throttle(u);
  const double k = p.rotor_gyro.thrust_coefficient_n_per_radps2;
  // spin directions (-1, +1, +1, -1): diagonal pairs alike (thrust_mixing.hpp)
  const double h_x = p.rotor_gyro.rotor_inertia_kgm2 * (-std::sqrt(f[0] / k) + std::sqrt(f[1] / k) +
                                                        std::sqrt(f[2] / k) - std::sqrt(f[3] / k));
  // M = -omega x h = -(0, 1, 0) x (h_x, 0, 0) = (0, 0, h_x)
  const double step = 1e-5;
  ASSERT_TRUE(plant.step(step));
  const double wz_dot = plant.state().body_rate_radps.z() / step;
  EXPECT_NEAR(wz_dot, h_x / p.inertia_kgm2(2, 2), 1e-3 * std::abs(h_x / p.inertia_kgm2(2, 2)));
  EXPECT_GT(std::abs(h_x), 1e-3);
}

// Roll and yaw rate damping (AeroRateDamping): in a steady airflow with no other moment, a roll
// rate about x_B decays as exp(-t / tau), tau = I_xx / (rho S b^2 V |C_lp| / 4), and so does a
// yaw rate about z_B with C_nr; without an airframe model there is none.
TEST(PlantPhysics, RollAndYawRateDampingInTheAirflow) {
  PlantParams p;
  p.gravity_mps2 = 0.0;  // the airflow stays steady: no fall, no thrust
  const AeroRateDamping& d = p.aero_rate_damping;
  const double speed = 12.0;
  const double per_rate = 0.25 * d.air_density_kg_per_m3 * d.reference_area_m2 *
                          d.reference_span_m * d.reference_span_m * speed;
  test::ZeroAero aero;
  for (int axis : {0, 2}) {
    Plant plant(p, &aero);
    PlantState s0;
    s0.position_ned_m = Eigen::Vector3d(0.0, 0.0, -100.0);
    s0.attitude_b_to_ned = Eigen::Quaterniond::Identity();  // x_B north, level
    s0.velocity_ned_mps = Eigen::Vector3d(speed, 0.0, 0.0);
    s0.body_rate_radps = 0.5 * Eigen::Vector3d::Unit(axis);
    ASSERT_TRUE(plant.reset(s0));
    const double c = axis == 0 ? d.roll_damping_per_rad : d.yaw_damping_per_rad;
    const double tau = p.inertia_kgm2(axis, axis) / (per_rate * std::abs(c));
    const double t_end = 0.2;
    for (int k = 0; k < 400; ++k) ASSERT_TRUE(plant.step(t_end / 400));
    // The body rotates about the axis it spins on: the airflow in B stays [V, 0, 0].
    EXPECT_NEAR(plant.state().body_rate_radps(axis), 0.5 * std::exp(-t_end / tau), 1e-6) << axis;
    EXPECT_LT(plant.outputs().aero_wrench.moment_b_nm(axis), 0.0) << axis;  // against the rate
  }
  // No airframe: no aerodynamics at all, no damping.
  Plant bare(p, nullptr);
  PlantState s0;
  s0.position_ned_m = Eigen::Vector3d(0.0, 0.0, -100.0);
  s0.velocity_ned_mps = Eigen::Vector3d(speed, 0.0, 0.0);
  s0.attitude_b_to_ned = Eigen::Quaterniond::Identity();
  s0.body_rate_radps = Eigen::Vector3d(0.5, 0.0, 0.0);
  ASSERT_TRUE(bare.reset(s0));
  for (int k = 0; k < 400; ++k) ASSERT_TRUE(bare.step(0.0005));
  EXPECT_NEAR(bare.state().body_rate_radps.x(), 0.5, 1e-9);
}

TEST(PlantPhysics, RateDampingParametersAreChecked) {
  PlantParams p;
  EXPECT_EQ(plant_params_error(p), nullptr);
  p.aero_rate_damping.roll_damping_per_rad = 0.1;  // would feed energy in
  EXPECT_NE(plant_params_error(p), nullptr);
  p = PlantParams{};
  p.aero_rate_damping.reference_span_m = std::nan("");
  EXPECT_NE(plant_params_error(p), nullptr);
}

}  // namespace
}  // namespace apflight::sitl
