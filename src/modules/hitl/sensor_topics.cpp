// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/sensor_topics.hpp"

#include <algorithm>

namespace apflight::hitl_module {

uint64_t BoardClock::on_sample(uint64_t sim_us, uint64_t board_us) {
  const int64_t offset = static_cast<int64_t>(board_us) - static_cast<int64_t>(sim_us);
  if (!have_) {
    offset_us_ = window_min_us_ = offset;
    window_start_us_ = board_us;
    have_ = true;
  }
  window_min_us_ = std::min(window_min_us_, offset);
  offset_us_ = std::min(offset_us_, offset);
  // Each window's minimum becomes the offset, so a clock that drifts is followed.
  if (board_us - window_start_us_ >= kWindowUs) {
    offset_us_ = window_min_us_;
    window_min_us_ = offset;
    window_start_us_ = board_us;
  }
  return std::min(to_board(sim_us), board_us);
}

uint64_t BoardClock::to_board(uint64_t sim_us) const {
  const int64_t t = static_cast<int64_t>(sim_us) + offset_us_;
  return t > 0 ? static_cast<uint64_t>(t) : 0;
}

msg::SensorImu imu_topic(const hitl::SensorReading& r, uint64_t sample_us, uint64_t now_us,
                         uint32_t dt_us) {
  msg::SensorImu m{};
  m.timestamp = now_us;
  m.timestamp_sample = sample_us;
  m.device_id = 1;
  for (int i = 0; i < 3; ++i) {
    m.gyro_radps[i] = r.gyro_radps[i];
    m.accel_mps2[i] = r.accel_mps2[i];
  }
  m.dt_us = dt_us;
  return m;
}

msg::SensorMag mag_topic(const hitl::SensorReading& r, uint64_t sample_us, uint64_t now_us) {
  msg::SensorMag m{};
  m.timestamp = now_us;
  m.timestamp_sample = sample_us;
  for (int i = 0; i < 3; ++i) m.field_gauss[i] = r.field_gauss[i];
  return m;
}

msg::SensorBaro baro_topic(const hitl::SensorReading& r, uint64_t sample_us, uint64_t now_us) {
  msg::SensorBaro m{};
  m.timestamp = now_us;
  m.timestamp_sample = sample_us;
  m.pressure_pa = r.pressure_pa;
  m.altitude_m = r.altitude_m;
  m.temperature_c = r.temperature_c;
  return m;
}

msg::SensorGnss gnss_topic(const hitl::GnssReading& g, uint64_t sample_us, uint64_t now_us,
                           float velocity_std_mps) {
  msg::SensorGnss m{};
  m.timestamp = now_us;
  m.timestamp_sample = sample_us;
  for (int i = 0; i < 3; ++i) {
    m.position_m[i] = g.position_ned_m[i];
    m.velocity_mps[i] = g.velocity_ned_mps[i];
  }
  m.position_std_m = std::max(g.horizontal_std_m, g.vertical_std_m);
  m.velocity_std_mps = velocity_std_mps;
  m.fix_type = g.fix_type;
  m.satellites_used = g.satellites;
  return m;
}

}  // namespace apflight::hitl_module
