// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/hil_sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace apflight::hitl {
namespace {

const Home kHome{geo::LocalProjection(47.397742, 8.545594), 488.0};

TEST(HilSensors, ImuMagAndBaroRoundTrip) {
  SensorReading r;
  r.time_us = 1'234'567;
  r.has_imu = true;
  r.gyro_radps = {0.1f, -0.2f, 0.3f};
  r.accel_mps2 = {0.5f, -0.25f, -9.81f};
  r.has_mag = true;
  r.field_gauss = {0.21f, 0.01f, 0.43f};
  r.has_baro = true;
  r.pressure_pa = 95461.25f;
  r.altitude_m = 5.5f;
  r.temperature_c = 15.0f;
  const mavlink::HilSensor m = encode_sensor(r);
  EXPECT_EQ(m.fields_updated, kFieldsImu | kFieldsMag | kFieldsBaro);
  EXPECT_FLOAT_EQ(m.abs_pressure, 954.6125f);  // hPa on the wire
  SensorReading back;
  ASSERT_TRUE(decode_sensor(m, &back));
  EXPECT_EQ(back.time_us, r.time_us);
  EXPECT_TRUE(back.has_imu && back.has_mag && back.has_baro);
  EXPECT_EQ(back.gyro_radps, r.gyro_radps);
  EXPECT_EQ(back.accel_mps2, r.accel_mps2);
  EXPECT_EQ(back.field_gauss, r.field_gauss);
  EXPECT_NEAR(back.pressure_pa, r.pressure_pa, 0.01f);
  EXPECT_EQ(back.altitude_m, r.altitude_m);
}

TEST(HilSensors, OnlyTheUpdatedPartsAreRead) {
  SensorReading r;
  r.has_imu = true;
  const mavlink::HilSensor m = encode_sensor(r);
  EXPECT_EQ(m.fields_updated, kFieldsImu);
  SensorReading back;
  ASSERT_TRUE(decode_sensor(m, &back));
  EXPECT_TRUE(back.has_imu);
  EXPECT_FALSE(back.has_mag);
  EXPECT_FALSE(back.has_baro);
}

TEST(HilSensors, NonFiniteOrImpossibleValuesAreRefusedPartByPart) {
  SensorReading r;
  r.has_imu = r.has_mag = r.has_baro = true;
  r.pressure_pa = 95000.0f;
  mavlink::HilSensor m = encode_sensor(r);
  m.ygyro = std::numeric_limits<float>::quiet_NaN();
  SensorReading back;
  EXPECT_FALSE(decode_sensor(m, &back));
  EXPECT_FALSE(back.has_imu);
  EXPECT_TRUE(back.has_mag);
  EXPECT_TRUE(back.has_baro);
  m = encode_sensor(r);
  m.abs_pressure = -1.0f;
  EXPECT_FALSE(decode_sensor(m, &back));
  EXPECT_TRUE(back.has_imu);
  EXPECT_FALSE(back.has_baro);
}

TEST(HilSensors, GnssRoundTripsToTheWireResolution) {
  GnssReading g;
  g.time_us = 5'000'000;
  g.position_ned_m = {123.456, -78.9, -12.345};
  g.velocity_ned_mps = {10.01f, -3.5f, 0.25f};
  g.horizontal_std_m = 0.02f;
  g.vertical_std_m = 0.04f;
  g.fix_type = 6;
  g.satellites = 24;
  const mavlink::HilGps m = encode_gnss(g, kHome);
  EXPECT_EQ(m.eph, 2);
  EXPECT_EQ(m.epv, 4);
  EXPECT_EQ(m.vn, 1001);
  EXPECT_EQ(m.alt, static_cast<int32_t>(std::lround((488.0 + 12.345) * 1000)));
  GnssReading back;
  ASSERT_TRUE(decode_gnss(m, kHome, &back));
  EXPECT_EQ(back.time_us, g.time_us);
  // 1e-7 degree is 1.1 cm of latitude.
  EXPECT_NEAR((back.position_ned_m - g.position_ned_m).head<2>().norm(), 0.0, 0.01);
  EXPECT_NEAR(back.position_ned_m.z(), g.position_ned_m.z(), 0.001);
  EXPECT_NEAR((back.velocity_ned_mps - g.velocity_ned_mps).norm(), 0.0f, 0.01f);
  EXPECT_FLOAT_EQ(back.horizontal_std_m, 0.02f);
  EXPECT_EQ(back.fix_type, 6);
  EXPECT_EQ(back.satellites, 24);
}

TEST(HilSensors, UnknownAccuracyAndImpossibleFixes) {
  GnssReading g;
  g.horizontal_std_m = std::numeric_limits<float>::quiet_NaN();
  mavlink::HilGps m = encode_gnss(g, kHome);
  EXPECT_EQ(m.eph, 65535);
  GnssReading back;
  ASSERT_TRUE(decode_gnss(m, kHome, &back));
  EXPECT_TRUE(std::isinf(back.horizontal_std_m));
  m.lat = 910'000'000;  // 91 degrees
  EXPECT_FALSE(decode_gnss(m, kHome, &back));
}

}  // namespace
}  // namespace apflight::hitl
