// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The sensor samples on the HITL link, both ways. HIL_SENSOR carries one IMU sample (gyro,
// accelerometer) and, when new ones were taken at the same instant, the magnetometer and the
// barometer (fields_updated says which); HIL_GPS one GNSS fix as WGS84 about the home point,
// with eph / epv carrying the horizontal / vertical 1-sigma accuracy in cm (as PX4's simulators
// fill them), UINT16_MAX when unknown. Decoding refuses what a driver would: non-finite values,
// a fix outside the valid latitude / longitude range.
#include <Eigen/Core>
#include <cstdint>

#include "apflight/mavlink/messages.hpp"
#include "geo/local_projection.hpp"

namespace apflight::hitl {

// HIL_SENSOR_UPDATED_FLAGS
inline constexpr uint32_t kFieldsImu = 0x3F;     // XACC .. ZGYRO
inline constexpr uint32_t kFieldsMag = 0x1C0;    // XMAG .. ZMAG
inline constexpr uint32_t kFieldsBaro = 0x1A00;  // ABS_PRESSURE, PRESSURE_ALT, TEMPERATURE

struct SensorReading {
  uint64_t time_us = 0;  // the simulator's time of the sample
  bool has_imu = false;
  Eigen::Vector3f gyro_radps = Eigen::Vector3f::Zero();
  Eigen::Vector3f accel_mps2 = Eigen::Vector3f::Zero();
  bool has_mag = false;
  Eigen::Vector3f field_gauss = Eigen::Vector3f::Zero();
  bool has_baro = false;
  float pressure_pa = 0.0f;
  float altitude_m = 0.0f;  // barometric altitude above home, up
  float temperature_c = 0.0f;
};

mavlink::HilSensor encode_sensor(const SensorReading& r);
// False (and *r cleared of what was refused) when a field it says is updated is not finite:
// the IMU, magnetometer and barometer parts are refused separately.
bool decode_sensor(const mavlink::HilSensor& m, SensorReading* r);

struct GnssReading {
  uint64_t time_us = 0;  // the simulator's time of validity of the fix
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();  // about home
  Eigen::Vector3f velocity_ned_mps = Eigen::Vector3f::Zero();
  float horizontal_std_m = 0.0f;
  float vertical_std_m = 0.0f;
  uint8_t fix_type = 0;  // GPS_FIX_TYPE: 0 none, 3 3-D, 5 RTK float, 6 RTK fixed
  uint8_t satellites = 0;
};

// The home point: the NED origin's latitude / longitude and altitude above sea level.
struct Home {
  geo::LocalProjection projection;
  double altitude_m;
};

mavlink::HilGps encode_gnss(const GnssReading& g, const Home& home);
// False for a fix no driver would pass on (out-of-range or non-finite position).
bool decode_gnss(const mavlink::HilGps& m, const Home& home, GnssReading* g);

}  // namespace apflight::hitl
