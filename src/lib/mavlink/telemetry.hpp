// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the vehicle tells a ground station: the telemetry messages built from a plain snapshot
// of the vehicle (the module fills it from its topics).
//
// Attitude goes out in the multicopter convention ground stations draw for a tail-sitter: the
// body frame turned so that the upright hover is level (x forward along the belly z_B, z down
// along -x_B, the thrust axis); level flight then reads as pitch -90 deg.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "apflight/mavlink/messages.hpp"
#include "commander/commander.hpp"

namespace apflight::mavlink {

struct Home {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;  // above mean sea level, of the local NED origin
};

struct BatteryView {
  bool present = false;
  double voltage_v = 0.0;
  double current_a = 0.0;
  double discharged_mah = 0.0;
  double remaining = 0.0;  // 0 .. 1
};

struct GnssView {
  bool present = false;
  uint8_t fix_type = 0;  // GPS_FIX_TYPE (0 none, 3 3-D, 6 RTK fixed): as sensor_gnss
  uint8_t satellites = 0;
  uint64_t sample_us = 0;
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  double position_std_m = 0.0;
};

struct VehicleView {
  uint64_t time_us = 0;  // vehicle time since boot
  commander::State state = commander::State::kDisarmed;
  uint8_t failsafe_bits = 0;  // any set: critical
  bool state_valid = false;   // an estimate is present and valid
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond body_to_ned = Eigen::Quaterniond::Identity();  // x_B the thrust axis
  Eigen::Vector3d rates_body_radps = Eigen::Vector3d::Zero();
  GnssView gnss;
  bool airspeed_present = false;
  double airspeed_mps = 0.0;
  double throttle_fraction = 0.0;  // mean motor thrust over the maximum, 0 .. 1
  BatteryView battery;
  Home home;
  uint16_t comm_drop_rate_centipercent = 0;
  uint16_t comm_errors = 0;
};

Heartbeat heartbeat(const VehicleView& v);
SysStatus sys_status(const VehicleView& v);
Attitude attitude(const VehicleView& v);
AttitudeQuaternion attitude_quaternion(const VehicleView& v);
LocalPositionNed local_position_ned(const VehicleView& v);
GlobalPositionInt global_position_int(const VehicleView& v);
GpsRawInt gps_raw_int(const VehicleView& v);
VfrHud vfr_hud(const VehicleView& v);
// The flight battery (id 0, all-flight, LiPo); without a reading every value is "unknown".
BatteryStatus battery_status(const VehicleView& v);

// VTOL state from the thrust axis' tilt from vertical, with hysteresis: the transitions are the
// band between the hover and the level-flight tilt, named by where the vehicle came from.
class VtolStateTracker {
 public:
  uint8_t update(const Eigen::Quaterniond& body_to_ned);
  uint8_t state() const { return state_; }

 private:
  uint8_t state_ = 3;  // MAV_VTOL_STATE_MC
};
ExtendedSysState extended_sys_state(const VehicleView& v, uint8_t vtol_state);

// The multicopter-convention attitude (see above) of a body-to-NED attitude.
Eigen::Quaterniond multicopter_attitude(const Eigen::Quaterniond& body_to_ned);
// Latitude, longitude [deg] and altitude [m] of a local NED point about home (flat earth,
// adequate within a few km of home).
Eigen::Vector3d geodetic_of(const Home& home, const Eigen::Vector3d& ned_m);

}  // namespace apflight::mavlink
