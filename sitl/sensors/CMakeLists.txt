# SPDX-License-Identifier: BSD-3-Clause
# SITL sensor models: IMU, GNSS, barometer, magnetometer, pitot airspeed (seeded, deterministic).
apflight_library(NAME sensors
  SOURCES imu.cpp gnss.cpp barometer.cpp magnetometer.cpp airspeed.cpp
  DEPENDS Eigen3::Eigen)
# Headers are included as "sensors/imu.hpp".
target_include_directories(apflight_sensors PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

apflight_test(NAME sensors
  SOURCES test/imu_test.cpp test/gnss_test.cpp test/baro_mag_test.cpp test/airspeed_test.cpp
  DEPENDS apflight::sensors)
