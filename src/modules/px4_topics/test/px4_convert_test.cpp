// SPDX-License-Identifier: BSD-3-Clause
#include "px4_topics/px4_convert.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "constants/constants.hpp"

namespace apflight::px4_topics {
namespace {

using C = msg::CommanderStatus;
using R = msg::TrajectoryReference;
using V = msg::VehicleStatus;

msg::VehicleState hover_state() {
  msg::VehicleState s{};
  s.timestamp = 2000;
  s.timestamp_sample = 1500;
  s.position_m[0] = 1.5;
  s.position_m[1] = -2.0;
  s.position_m[2] = -10.0;
  s.velocity_mps[2] = -0.5;
  // Nose (x_b) up: pitch +90 deg about y.
  s.q[0] = std::sqrt(0.5);
  s.q[2] = std::sqrt(0.5);
  s.specific_force_mps2[0] = kGravity_mps2;  // thrust holding the weight, along the nose
  s.position_std_m[0] = 0.3f;
  s.position_std_m[1] = 0.4f;
  s.position_std_m[2] = 0.5f;
  s.position_valid = s.velocity_valid = true;
  return s;
}

TEST(Px4Convert, LocalPositionIsNedWithWorldAcceleration) {
  const Home home{geo::LocalProjection(47.0, 8.0), 500.0};
  const msg::VehicleLocalPosition p = local_position(hover_state(), home, 1000);
  EXPECT_EQ(p.timestamp, 2000u);
  EXPECT_EQ(p.timestamp_sample, 1500u);
  EXPECT_FLOAT_EQ(p.x, 1.5f);
  EXPECT_FLOAT_EQ(p.y, -2.0f);
  EXPECT_FLOAT_EQ(p.z, -10.0f);
  EXPECT_FLOAT_EQ(p.vz, -0.5f);
  EXPECT_FLOAT_EQ(p.z_deriv, -0.5f);
  // Thrust along the nose pointing up cancels gravity: no acceleration in NED.
  EXPECT_NEAR(p.ax, 0.0f, 1e-5f);
  EXPECT_NEAR(p.az, 0.0f, 1e-5f);
  EXPECT_FLOAT_EQ(p.eph, 0.4f);
  EXPECT_FLOAT_EQ(p.epv, 0.5f);
  EXPECT_TRUE(p.xy_valid && p.z_valid && p.v_xy_valid && p.xy_global);
  EXPECT_DOUBLE_EQ(p.ref_lat, 47.0);
  EXPECT_FLOAT_EQ(p.ref_alt, 500.0f);
  EXPECT_EQ(p.ref_timestamp, 1000u);
}

TEST(Px4Convert, TailsitterHoverIsLevelInTheMulticopterFrame) {
  const msg::VehicleAttitude a = attitude(hover_state());
  // Nose up (pitch +90 deg in our body frame) is PX4's level multicopter attitude.
  EXPECT_NEAR(std::abs(a.q[0]), 1.0f, 1e-6f);
  EXPECT_NEAR(a.q[2], 0.0f, 1e-6f);
  EXPECT_FLOAT_EQ(a.delta_q_reset[0], 1.0f);
  // Level flight heading north (body = NED): the multicopter frame is pitched -90 deg.
  const Eigen::Quaterniond m = multicopter_attitude(Eigen::Quaterniond::Identity());
  const Eigen::Vector3d z_m = m * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(z_m.x(), -1.0, 1e-12);  // z_M = -x_B: the tail points back
  // Rates: x_M = z_B, y_M = y_B, z_M = -x_B.
  msg::VehicleState s = hover_state();
  s.angular_velocity_radps[0] = 0.1;
  s.angular_velocity_radps[1] = 0.2;
  s.angular_velocity_radps[2] = 0.3;
  const msg::VehicleAngularVelocity w = angular_velocity(s);
  EXPECT_FLOAT_EQ(w.xyz[0], 0.3f);
  EXPECT_FLOAT_EQ(w.xyz[1], 0.2f);
  EXPECT_FLOAT_EQ(w.xyz[2], -0.1f);
}

TEST(Px4Convert, SetpointsAreNormalizedAlongTheThrustAxis) {
  msg::RateSetpoint r{};
  r.timestamp = 7;
  r.angular_velocity_radps[0] = 0.1f;
  r.angular_velocity_radps[1] = -0.2f;
  r.angular_velocity_radps[2] = 0.3f;
  r.thrust_n = 24.0f;
  const msg::VehicleRatesSetpoint v = rates_setpoint(r, 48.0);
  EXPECT_FLOAT_EQ(v.roll, 0.3f);
  EXPECT_FLOAT_EQ(v.pitch, -0.2f);
  EXPECT_FLOAT_EQ(v.yaw, -0.1f);
  EXPECT_FLOAT_EQ(v.thrust_body[2], -0.5f);  // PX4: negative z is up the thrust
  EXPECT_FLOAT_EQ(v.thrust_body[0], 0.0f);
  // A bad full scale gives NaN, not a division by zero.
  EXPECT_TRUE(std::isnan(rates_setpoint(r, 0.0).thrust_body[2]));

  msg::MpcCommand c{};
  c.q_predicted[0] = std::sqrt(0.5);  // hover, nose up
  c.q_predicted[2] = std::sqrt(0.5);
  for (double& f : c.motor_thrust_n) f = 3.0;
  const msg::VehicleAttitudeSetpoint a = attitude_setpoint(c, 48.0);
  EXPECT_NEAR(a.q_d[0], 1.0f, 1e-6f);
  EXPECT_FLOAT_EQ(a.thrust_body[2], -0.25f);
}

TEST(Px4Convert, PositionSetpointIsTheTrackedReference) {
  R r{};
  r.timestamp = 3000;
  r.position_m[0] = 4.0;
  r.position_m[2] = -12.0;
  r.velocity_mps[1] = 11.5;
  r.acceleration_mps2[0] = -2.0;
  r.lateral_axis[0] = -1.0;  // right wing pointing South: the multicopter x axis points East
  const msg::VehicleLocalPositionSetpoint sp = local_position_setpoint(r);
  EXPECT_EQ(sp.timestamp, 3000u);
  EXPECT_FLOAT_EQ(sp.x, 4.0f);
  EXPECT_FLOAT_EQ(sp.y, 0.0f);
  EXPECT_FLOAT_EQ(sp.z, -12.0f);
  EXPECT_FLOAT_EQ(sp.vy, 11.5f);
  EXPECT_FLOAT_EQ(sp.acceleration[0], -2.0f);
  EXPECT_NEAR(sp.yaw, M_PI / 2, 1e-6);
  EXPECT_TRUE(std::isnan(sp.thrust[2]));
  EXPECT_TRUE(std::isnan(sp.yawspeed));
  r.lateral_axis[0] = 0.0;
  r.lateral_axis[1] = 1.0;  // right wing East: facing North
  EXPECT_NEAR(local_position_setpoint(r).yaw, 0.0, 1e-6);
  r.lateral_axis[1] = 0.0;  // no lateral axis: no heading
  EXPECT_TRUE(std::isnan(local_position_setpoint(r).yaw));
}

TEST(Px4Convert, MotorsAreNaNWhenDisarmedAndNormalizedWhenArmed) {
  msg::MotorThrust m{};
  m.timestamp = 9;
  m.thrust_n[0] = 6.0f;
  m.thrust_n[3] = 12.0f;
  msg::ActuatorMotors a = actuator_motors(m, 12.0);
  for (float v : a.control) EXPECT_TRUE(std::isnan(v));
  m.armed = true;
  a = actuator_motors(m, 12.0);
  EXPECT_FLOAT_EQ(a.control[0], 0.5f);
  EXPECT_FLOAT_EQ(a.control[1], 0.0f);
  EXPECT_FLOAT_EQ(a.control[3], 1.0f);
  for (int i = 4; i < 12; ++i) EXPECT_TRUE(std::isnan(a.control[i]));
}

TEST(Px4Convert, GpsIsTheLocalFixProjectedAboutHome) {
  const Home home{geo::LocalProjection(47.0, 8.0), 500.0};
  msg::SensorGnss g{};
  g.position_m[0] = 111.0;
  g.position_m[2] = -20.0;
  g.velocity_mps[0] = 3.0f;
  g.velocity_mps[1] = 4.0f;
  g.fix_type = msg::SensorGnss::FIX_3D;
  const msg::VehicleGpsPosition p = gps_position(g, home);
  double n = 0, e = 0;
  home.projection.to_local({p.latitude_deg, p.longitude_deg}, &n, &e);
  EXPECT_NEAR(n, 111.0, 1e-6);
  EXPECT_NEAR(e, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(p.altitude_msl_m, 520.0);
  EXPECT_FLOAT_EQ(p.vel_m_s, 5.0f);
  EXPECT_NEAR(p.cog_rad, std::atan2(4.0, 3.0), 1e-6);
  EXPECT_TRUE(p.vel_ned_valid);
  EXPECT_EQ(p.fix_type, 3);
}

TEST(Px4Convert, NavStatesUsePx4Numbers) {
  EXPECT_EQ(px4_nav_state(C::NAV_TAKEOFF), 17);
  EXPECT_EQ(px4_nav_state(C::NAV_MISSION), 3);
  EXPECT_EQ(px4_nav_state(C::NAV_LAND), 18);
  EXPECT_EQ(px4_nav_state(C::NAV_HOLD), 4);
  EXPECT_EQ(px4_nav_state(C::NAV_DISARMED), 4);
}

TEST(Px4Convert, VtolStateFollowsTheMissionPhase) {
  VtolState v = vtol_state(C::NAV_MISSION, true, R::PHASE_FORWARD_TRANSITION);
  EXPECT_EQ(v.vehicle_type, V::VEHICLE_TYPE_ROTARY_WING);
  EXPECT_TRUE(v.in_transition_mode && v.in_transition_to_fw);
  v = vtol_state(C::NAV_MISSION, true, R::PHASE_LEVEL);
  EXPECT_EQ(v.vehicle_type, V::VEHICLE_TYPE_FIXED_WING);
  EXPECT_FALSE(v.in_transition_mode);
  v = vtol_state(C::NAV_MISSION, true, R::PHASE_BACKWARD_TRANSITION);
  EXPECT_EQ(v.vehicle_type, V::VEHICLE_TYPE_FIXED_WING);
  EXPECT_TRUE(v.in_transition_mode);
  EXPECT_FALSE(v.in_transition_to_fw);
  // Outside a mission, or without a reference, the vehicle hovers.
  v = vtol_state(C::NAV_HOLD, true, R::PHASE_LEVEL);
  EXPECT_EQ(v.vehicle_type, V::VEHICLE_TYPE_ROTARY_WING);
  v = vtol_state(C::NAV_MISSION, false, R::PHASE_LEVEL);
  EXPECT_EQ(v.vehicle_type, V::VEHICLE_TYPE_ROTARY_WING);
}

TEST(Px4Convert, StatusLatchesArmingAndTakeoffTimes) {
  StatusConverter sc;
  C c{};
  c.timestamp = 100;
  V s = sc.convert(c, {});
  EXPECT_EQ(s.arming_state, V::ARMING_STATE_DISARMED);
  EXPECT_EQ(s.armed_time, 0u);
  EXPECT_TRUE(s.is_vtol && s.is_vtol_tailsitter);
  c.armed = true;
  c.timestamp = 200;
  c.nav_state = C::NAV_ARMED;
  s = sc.convert(c, {});
  EXPECT_EQ(s.arming_state, V::ARMING_STATE_ARMED);
  EXPECT_EQ(s.armed_time, 200u);
  EXPECT_EQ(s.takeoff_time, 0u);
  c.timestamp = 300;
  c.nav_state = C::NAV_TAKEOFF;
  c.state_entered_us = 290;
  s = sc.convert(c, {});
  EXPECT_EQ(s.armed_time, 200u);
  EXPECT_EQ(s.takeoff_time, 290u);
  EXPECT_EQ(s.nav_state_timestamp, 290u);
  c.timestamp = 400;
  c.nav_state = C::NAV_MISSION;
  c.failsafe = C::FAILSAFE_MPC;
  s = sc.convert(c, {});
  EXPECT_EQ(s.takeoff_time, 290u);
  EXPECT_TRUE(s.failsafe);
  c.armed = false;
  s = sc.convert(c, {});
  EXPECT_EQ(s.armed_time, 0u);
}

}  // namespace
}  // namespace apflight::px4_topics
