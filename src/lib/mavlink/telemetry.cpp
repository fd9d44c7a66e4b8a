// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/telemetry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mavlink/mav_enums.hpp"

namespace apflight::mavlink {

namespace {

constexpr double kEarthRadiusM = 6378137.0;
constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kHoverTiltMaxRad = 35.0 * M_PI / 180.0;  // below: multicopter
constexpr double kLevelTiltMinRad = 65.0 * M_PI / 180.0;  // above: fixed-wing

uint32_t boot_ms(const VehicleView& v) {
  return static_cast<uint32_t>(v.time_us / 1000);
}

// Clamps to the integer type's range; a non-finite value becomes the type's "unknown" (max).
template <class Int>
Int saturate(double x) {
  if (!std::isfinite(x)) return std::numeric_limits<Int>::max();
  const double lo = static_cast<double>(std::numeric_limits<Int>::min());
  const double hi = static_cast<double>(std::numeric_limits<Int>::max());
  return static_cast<Int>(std::lround(std::clamp(x, lo, hi)));
}

// Course over ground in centidegrees 0 .. 35999; UINT16_MAX when not moving.
uint16_t course_cdeg(const Eigen::Vector3d& v_ned) {
  if (std::hypot(v_ned.x(), v_ned.y()) < 0.2) return std::numeric_limits<uint16_t>::max();
  double deg = std::atan2(v_ned.y(), v_ned.x()) * kRadToDeg;
  if (deg < 0.0) deg += 360.0;
  return static_cast<uint16_t>(std::min(35999L, std::lround(deg * 100.0)));
}

// Euler angles (roll, pitch, yaw; ZYX) of a rotation.
Eigen::Vector3d euler_zyx(const Eigen::Quaterniond& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

// Body frame to multicopter frame: x_mc = z_B, y_mc = y_B, z_mc = -x_B (a -90 deg turn about y).
const Eigen::Quaterniond& mc_to_body() {
  static const Eigen::Quaterniond q(Eigen::AngleAxisd(-M_PI / 2.0, Eigen::Vector3d::UnitY()));
  return q;
}

Eigen::Vector3d mc_rates(const VehicleView& v) {
  return mc_to_body().conjugate() * v.rates_body_radps;
}

// Heading of the multicopter frame's x axis (the direction of forward flight), 0 .. 360 deg.
double heading_deg(const VehicleView& v) {
  const double deg = euler_zyx(multicopter_attitude(v.body_to_ned)).z() * kRadToDeg;
  return deg < 0.0 ? deg + 360.0 : deg;
}

}  // namespace

Eigen::Quaterniond multicopter_attitude(const Eigen::Quaterniond& body_to_ned) {
  return (body_to_ned.normalized() * mc_to_body()).normalized();
}

Eigen::Vector3d geodetic_of(const Home& home, const Eigen::Vector3d& ned_m) {
  const double lat0 = home.latitude_deg / kRadToDeg;
  const double lat = home.latitude_deg + ned_m.x() / kEarthRadiusM * kRadToDeg;
  const double cos_lat = std::max(1e-6, std::cos(lat0));
  const double lon = home.longitude_deg + ned_m.y() / (kEarthRadiusM * cos_lat) * kRadToDeg;
  return {lat, lon, home.altitude_m - ned_m.z()};
}

Heartbeat heartbeat(const VehicleView& v) {
  Heartbeat m;
  m.type = kMavTypeVtolTailsitterQuadrotor;
  m.autopilot = kMavAutopilotGeneric;
  m.custom_mode = static_cast<uint32_t>(v.state);  // the commander's state, numbered as nav_state
  m.base_mode = kModeFlagCustomModeEnabled;
  if (v.state != commander::State::kDisarmed) m.base_mode |= kModeFlagSafetyArmed;
  if (commander::airborne(v.state)) {
    m.base_mode |= kModeFlagStabilizeEnabled | kModeFlagGuidedEnabled | kModeFlagAutoEnabled;
  }
  m.system_status = v.failsafe_bits != 0                     ? kMavStateCritical
                    : v.state == commander::State::kDisarmed ? kMavStateStandby
                                                             : kMavStateActive;
  m.mavlink_version = kMavVersion;
  return m;
}

SysStatus sys_status(const VehicleView& v) {
  SysStatus m;
  const uint32_t sensors = kSensorGyro | kSensorAccel | kSensorMag | kSensorAbsPressure |
                           kSensorGps | kSensorAngularRateControl | kSensorAttitudeStabilization |
                           kSensorXyPositionControl | kSensorMotorOutputs |
                           (v.airspeed_present ? kSensorDiffPressure : 0U);
  m.onboard_control_sensors_present = sensors;
  m.onboard_control_sensors_enabled = sensors;
  uint32_t health = sensors;
  if (!v.state_valid) health &= ~(kSensorAttitudeStabilization | kSensorXyPositionControl);
  if (!v.gnss.present || v.gnss.fix_type < 3) health &= ~kSensorGps;
  m.onboard_control_sensors_health = health;
  const BatteryStatus b = battery_status(v);
  m.voltage_battery = b.voltages[0];
  m.current_battery = b.current_battery;
  m.battery_remaining = b.battery_remaining;
  m.drop_rate_comm = v.comm_drop_rate_centipercent;
  m.errors_comm = v.comm_errors;
  return m;
}

namespace {
// value * scale rounded into T's range; `unknown` when not finite or out of it.
template <class T>
T scaled(double value, double scale, T unknown) {
  const double x = std::round(value * scale);
  if (!std::isfinite(x) || x < std::numeric_limits<T>::lowest() ||
      x > std::numeric_limits<T>::max())
    return unknown;
  return static_cast<T>(x);
}
}  // namespace

BatteryStatus battery_status(const VehicleView& v) {
  constexpr uint16_t kNoVoltage = std::numeric_limits<uint16_t>::max();
  BatteryStatus m;
  m.battery_function = 1;  // MAV_BATTERY_FUNCTION_ALL
  m.type = 3;              // MAV_BATTERY_TYPE_LIPO
  m.temperature = std::numeric_limits<int16_t>::max();
  for (uint16_t& cell : m.voltages) cell = kNoVoltage;
  m.current_battery = -1;
  m.current_consumed = -1;
  m.energy_consumed = -1;
  m.battery_remaining = -1;
  if (!v.battery.present) return m;
  // The pack's voltage in the first cell field (as PX4 sends a pack without cell readings).
  m.voltages[0] = scaled<uint16_t>(v.battery.voltage_v, 1000.0, kNoVoltage);
  m.current_battery = scaled<int16_t>(v.battery.current_a, 100.0, -1);
  m.current_consumed = scaled<int32_t>(v.battery.discharged_mah, 1.0, -1);
  const double pct = std::clamp(v.battery.remaining, 0.0, 1.0) * 100.0;
  m.battery_remaining = std::isfinite(v.battery.remaining) ? scaled<int8_t>(pct, 1.0, -1) : -1;
  return m;
}

Attitude attitude(const VehicleView& v) {
  Attitude m;
  m.time_boot_ms = boot_ms(v);
  const Eigen::Vector3d e = euler_zyx(multicopter_attitude(v.body_to_ned));
  const Eigen::Vector3d w = mc_rates(v);
  m.roll = static_cast<float>(e.x());
  m.pitch = static_cast<float>(e.y());
  m.yaw = static_cast<float>(e.z());
  m.rollspeed = static_cast<float>(w.x());
  m.pitchspeed = static_cast<float>(w.y());
  m.yawspeed = static_cast<float>(w.z());
  return m;
}

AttitudeQuaternion attitude_quaternion(const VehicleView& v) {
  AttitudeQuaternion m;
  m.time_boot_ms = boot_ms(v);
  const Eigen::Quaterniond q = multicopter_attitude(v.body_to_ned);
  const Eigen::Vector3d w = mc_rates(v);
  m.q1 = static_cast<float>(q.w());
  m.q2 = static_cast<float>(q.x());
  m.q3 = static_cast<float>(q.y());
  m.q4 = static_cast<float>(q.z());
  m.rollspeed = static_cast<float>(w.x());
  m.pitchspeed = static_cast<float>(w.y());
  m.yawspeed = static_cast<float>(w.z());
  return m;
}

LocalPositionNed local_position_ned(const VehicleView& v) {
  LocalPositionNed m;
  m.time_boot_ms = boot_ms(v);
  m.x = static_cast<float>(v.position_ned_m.x());
  m.y = static_cast<float>(v.position_ned_m.y());
  m.z = static_cast<float>(v.position_ned_m.z());
  m.vx = static_cast<float>(v.velocity_ned_mps.x());
  m.vy = static_cast<float>(v.velocity_ned_mps.y());
  m.vz = static_cast<float>(v.velocity_ned_mps.z());
  return m;
}

GlobalPositionInt global_position_int(const VehicleView& v) {
  GlobalPositionInt m;
  m.time_boot_ms = boot_ms(v);
  const Eigen::Vector3d g = geodetic_of(v.home, v.position_ned_m);
  m.lat = saturate<int32_t>(g.x() * 1e7);
  m.lon = saturate<int32_t>(g.y() * 1e7);
  m.alt = saturate<int32_t>(g.z() * 1e3);
  m.relative_alt = saturate<int32_t>(-v.position_ned_m.z() * 1e3);
  m.vx = saturate<int16_t>(v.velocity_ned_mps.x() * 100.0);
  m.vy = saturate<int16_t>(v.velocity_ned_mps.y() * 100.0);
  m.vz = saturate<int16_t>(v.velocity_ned_mps.z() * 100.0);
  m.hdg = static_cast<uint16_t>(std::min(35999L, std::lround(heading_deg(v) * 100.0)));
  return m;
}

GpsRawInt gps_raw_int(const VehicleView& v) {
  GpsRawInt m;
  m.time_usec = v.gnss.sample_us;
  m.fix_type = v.gnss.present ? v.gnss.fix_type : 0;
  const Eigen::Vector3d g = geodetic_of(v.home, v.gnss.position_ned_m);
  m.lat = saturate<int32_t>(g.x() * 1e7);
  m.lon = saturate<int32_t>(g.y() * 1e7);
  m.alt = saturate<int32_t>(g.z() * 1e3);
  m.eph = saturate<uint16_t>(v.gnss.position_std_m * 100.0);
  m.epv = m.eph;
  m.vel = saturate<uint16_t>(std::hypot(v.gnss.velocity_ned_mps.x(), v.gnss.velocity_ned_mps.y()) *
                             100.0);
  m.cog = course_cdeg(v.gnss.velocity_ned_mps);
  m.satellites_visible = v.gnss.present ? v.gnss.satellites : 255;
  m.h_acc = saturate<uint32_t>(v.gnss.position_std_m * 1000.0);
  m.v_acc = m.h_acc;
  return m;
}

VfrHud vfr_hud(const VehicleView& v) {
  VfrHud m;
  const double ground = std::hypot(v.velocity_ned_mps.x(), v.velocity_ned_mps.y());
  // Without a pitot the ground speed stands in for the air speed, as a ground station expects
  // a number here; SYS_STATUS tells whether a differential-pressure sensor is present.
  m.airspeed = static_cast<float>(v.airspeed_present ? v.airspeed_mps : ground);
  m.groundspeed = static_cast<float>(ground);
  m.heading = saturate<int16_t>(std::fmod(heading_deg(v), 360.0));
  m.throttle = saturate<uint16_t>(std::clamp(v.throttle_fraction, 0.0, 1.0) * 100.0);
  m.alt = static_cast<float>(v.home.altitude_m - v.position_ned_m.z());
  m.climb = static_cast<float>(-v.velocity_ned_mps.z());
  return m;
}

uint8_t VtolStateTracker::update(const Eigen::Quaterniond& body_to_ned) {
  const Eigen::Vector3d thrust_axis = body_to_ned.normalized() * Eigen::Vector3d::UnitX();
  const double tilt = std::acos(std::clamp(-thrust_axis.z(), -1.0, 1.0));
  if (tilt < kHoverTiltMaxRad) {
    state_ = kVtolMc;
  } else if (tilt > kLevelTiltMinRad) {
    state_ = kVtolFw;
  } else if (state_ == kVtolMc) {
    state_ = kVtolTransitionToFw;
  } else if (state_ == kVtolFw) {
    state_ = kVtolTransitionToMc;
  }
  return state_;
}

ExtendedSysState extended_sys_state(const VehicleView& v, uint8_t vtol_state) {
  ExtendedSysState m;
  m.vtol_state = vtol_state;
  switch (v.state) {
    case commander::State::kDisarmed:
    case commander::State::kArmed: m.landed_state = kLandedOnGround; break;
    case commander::State::kTakeoff: m.landed_state = kLandedTakeoff; break;
    case commander::State::kLand: m.landed_state = kLandedLanding; break;
    case commander::State::kHold:
    case commander::State::kMission: m.landed_state = kLandedInAir; break;
  }
  return m;
}

}  // namespace apflight::mavlink
