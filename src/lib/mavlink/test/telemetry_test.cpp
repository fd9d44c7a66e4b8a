// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mavlink/mav_enums.hpp"
#include "mavlink/telemetry.hpp"

using namespace apflight::mavlink;
using apflight::commander::State;

namespace {

// Upright hover (x_B up, belly z_B toward north), as the plant starts.
Eigen::Quaterniond upright_facing_north() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, 0, -1);  // x_B up
  r.col(2) = Eigen::Vector3d(1, 0, 0);   // z_B north
  r.col(1) = r.col(2).cross(r.col(0));
  return Eigen::Quaterniond(r);
}

// Level flight toward east: nose x_B east, belly z_B down.
Eigen::Quaterniond level_toward_east() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, 1, 0);
  r.col(2) = Eigen::Vector3d(0, 0, 1);
  r.col(1) = r.col(2).cross(r.col(0));
  return Eigen::Quaterniond(r);
}

}  // namespace

TEST(MavlinkTelemetry, HoverReadsLevelAndLevelFlightPitchesDown) {
  VehicleView v;
  v.body_to_ned = upright_facing_north();
  v.rates_body_radps = Eigen::Vector3d(0.3, 0.0, 0.0);  // about the thrust axis: yaw
  const Attitude a = attitude(v);
  EXPECT_NEAR(a.roll, 0.0, 1e-6);
  EXPECT_NEAR(a.pitch, 0.0, 1e-6);
  EXPECT_NEAR(a.yaw, 0.0, 1e-6);
  EXPECT_NEAR(a.yawspeed, -0.3, 1e-6);  // z_mc = -x_B
  v.body_to_ned = level_toward_east();
  const Attitude b = attitude(v);
  EXPECT_NEAR(b.pitch, -M_PI / 2, 1e-3);
  const AttitudeQuaternion q = attitude_quaternion(v);
  EXPECT_NEAR(q.q1 * q.q1 + q.q2 * q.q2 + q.q3 * q.q3 + q.q4 * q.q4, 1.0, 1e-6);
}

TEST(MavlinkTelemetry, PositionsAboutHome) {
  VehicleView v;
  v.home = {47.0, 8.0, 500.0};
  v.position_ned_m = Eigen::Vector3d(111.32, 0.0, -20.0);  // ~0.001 deg north, 20 m up
  v.velocity_ned_mps = Eigen::Vector3d(3.0, -4.0, 1.0);
  v.time_us = 12'345'678;
  const GlobalPositionInt g = global_position_int(v);
  EXPECT_NEAR(g.lat, 470010000, 20);
  EXPECT_EQ(g.lon, 80000000);
  EXPECT_EQ(g.alt, 520000);
  EXPECT_EQ(g.relative_alt, 20000);
  EXPECT_EQ(g.vx, 300);
  EXPECT_EQ(g.vy, -400);
  EXPECT_EQ(g.time_boot_ms, 12345u);
  const VfrHud h = vfr_hud(v);
  EXPECT_FLOAT_EQ(h.groundspeed, 5.0F);
  EXPECT_FLOAT_EQ(h.airspeed, 5.0F);  // no pitot: ground speed
  EXPECT_FLOAT_EQ(h.climb, -1.0F);
  EXPECT_FLOAT_EQ(h.alt, 520.0F);
  v.gnss.present = true;
  v.gnss.fix_type = 3;
  v.gnss.position_std_m = 0.5;
  v.gnss.velocity_ned_mps = Eigen::Vector3d(0.0, 2.0, 0.0);
  const GpsRawInt r = gps_raw_int(v);
  EXPECT_EQ(r.fix_type, 3);
  EXPECT_EQ(r.eph, 50);
  EXPECT_EQ(r.cog, 9000);  // east
  EXPECT_EQ(r.vel, 200);
}

TEST(MavlinkTelemetry, HeartbeatModeFollowsTheCommander) {
  VehicleView v;
  Heartbeat h = heartbeat(v);
  EXPECT_EQ(h.type, kMavTypeVtolTailsitterQuadrotor);
  EXPECT_EQ(h.base_mode & kModeFlagSafetyArmed, 0);
  EXPECT_EQ(h.system_status, kMavStateStandby);
  v.state = State::kMission;
  h = heartbeat(v);
  EXPECT_NE(h.base_mode & kModeFlagSafetyArmed, 0);
  EXPECT_NE(h.base_mode & kModeFlagAutoEnabled, 0);
  EXPECT_EQ(h.custom_mode, static_cast<uint32_t>(State::kMission));
  EXPECT_EQ(h.system_status, kMavStateActive);
  v.failsafe_bits = 4;
  EXPECT_EQ(heartbeat(v).system_status, kMavStateCritical);
  EXPECT_EQ(extended_sys_state(v, kVtolFw).landed_state, kLandedInAir);
  v.state = State::kTakeoff;
  EXPECT_EQ(extended_sys_state(v, kVtolMc).landed_state, kLandedTakeoff);
}

TEST(MavlinkTelemetry, VtolStateTransitionsNamedByWhereTheyCameFrom) {
  VtolStateTracker t;
  auto tilted = [](double deg) {
    return upright_facing_north() *
           Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  };
  EXPECT_EQ(t.update(tilted(10)), kVtolMc);
  EXPECT_EQ(t.update(tilted(50)), kVtolTransitionToFw);
  EXPECT_EQ(t.update(tilted(80)), kVtolFw);
  EXPECT_EQ(t.update(tilted(50)), kVtolTransitionToMc);
  EXPECT_EQ(t.update(tilted(20)), kVtolMc);
}

TEST(MavlinkTelemetry, NonFiniteValuesBecomeUnknownNotGarbage) {
  VehicleView v;
  v.position_ned_m = Eigen::Vector3d(std::nan(""), 0.0, 0.0);
  v.gnss.position_std_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(global_position_int(v).lat, INT32_MAX);
  EXPECT_EQ(gps_raw_int(v).eph, UINT16_MAX);
}

TEST(MavlinkTelemetry, BatteryInMavlinkUnitsOrUnknown) {
  VehicleView v;
  BatteryStatus none = battery_status(v);
  EXPECT_EQ(none.voltages[0], 65535);
  EXPECT_EQ(none.current_battery, -1);
  EXPECT_EQ(none.battery_remaining, -1);
  EXPECT_EQ(sys_status(v).voltage_battery, 65535);
  v.battery = {true, 15.234, 21.57, 812.4, 0.634};
  const BatteryStatus b = battery_status(v);
  EXPECT_EQ(b.voltages[0], 15234);  // mV
  for (int i = 1; i < 10; ++i) EXPECT_EQ(b.voltages[i], 65535);
  EXPECT_EQ(b.current_battery, 2157);  // cA
  EXPECT_EQ(b.current_consumed, 812);  // mAh
  EXPECT_EQ(b.battery_remaining, 63);  // %
  EXPECT_EQ(b.type, 3);                // LiPo
  const SysStatus s = sys_status(v);
  EXPECT_EQ(s.voltage_battery, 15234);
  EXPECT_EQ(s.current_battery, 2157);
  EXPECT_EQ(s.battery_remaining, 63);
  // Not finite or out of the field's range: unknown, never a wrapped value.
  v.battery = {true, std::nan(""), 1e6, std::nan(""), std::nan("")};
  const BatteryStatus bad = battery_status(v);
  EXPECT_EQ(bad.voltages[0], 65535);
  EXPECT_EQ(bad.current_battery, -1);
  EXPECT_EQ(bad.current_consumed, -1);
  EXPECT_EQ(bad.battery_remaining, -1);
}
