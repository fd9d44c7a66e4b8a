// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The HITL link's sensor readings as the sensor topics a driver would publish, stamped on the
// board's clock: the simulator's sample time plus the smallest offset between the two clocks
// seen (the transport's fastest delivery), so that the samples keep the simulator's spacing.
#include <cstdint>

#include "apflight/msg/topics.hpp"
#include "hitl/hil_sensors.hpp"

namespace apflight::hitl_module {

class BoardClock {
 public:
  // A sample of the simulator's time sim_us received at board_us; returns it on the board clock.
  uint64_t on_sample(uint64_t sim_us, uint64_t board_us);
  // The simulator's time sim_us on the board clock (e.g. a GNSS fix's time of validity).
  uint64_t to_board(uint64_t sim_us) const;

 private:
  static constexpr uint64_t kWindowUs = 1'000'000;  // the offset follows drift at this pace
  int64_t offset_us_ = 0;
  int64_t window_min_us_ = 0;
  uint64_t window_start_us_ = 0;
  bool have_ = false;
};

msg::SensorImu imu_topic(const hitl::SensorReading& r, uint64_t sample_us, uint64_t now_us,
                         uint32_t dt_us);
msg::SensorMag mag_topic(const hitl::SensorReading& r, uint64_t sample_us, uint64_t now_us);
msg::SensorBaro baro_topic(const hitl::SensorReading& r, uint64_t sample_us, uint64_t now_us);
msg::SensorGnss gnss_topic(const hitl::GnssReading& g, uint64_t sample_us, uint64_t now_us,
                           float velocity_std_mps);

}  // namespace apflight::hitl_module
