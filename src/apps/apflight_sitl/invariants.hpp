// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Invariants checked on every physics step of every SITL run (metrics.json -> invariants; a
// violation fails the run):
//   - every message published on any topic has only finite floating-point fields (generated
//     check, apflight/msg/all_finite.hpp), read generation by generation from the bus;
//   - motor commands in range: motor_thrust thrusts in [0, motor maximum], DShot frames with
//     a valid CRC and a stop or throttle value, no demand clamped by dshot_output;
//   - the 400 Hz loop meets its deadline: while armed, every IMU sample yields a motor_thrust
//     message, in lockstep before the plant integrates the next physics step, in real-time mode
//     before the next IMU sample; neither the rate_ctrl nor the estimator queue records a
//     missed period. In real-time mode an IMU sample published less than half an IMU period
//     of wall time after the one before is not judged (the simulator woke late and publishes
//     the samples it owes back to back, so the firmware had no period to answer); those are
//     counted (sim_late_imu_samples), and the queues' deadline counters judge the firmware.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"

namespace apflight::sitl_app {

class InvariantMonitor {
 public:
  InvariantMonitor(double motor_max_thrust_n, bool lockstep);
  // Lockstep: after the firmware ran for t_us (mgr.advance_to(t_us)). Real-time mode: right
  // after the sensors of t_us were published, wall_us the wall clock then.
  void step(uint64_t t_us, uint64_t wall_us = 0);
  // Work-queue deadline misses at the end of the run (added to the verdict).
  void set_queue_deadline_misses(uint64_t rate_ctrl, uint64_t estimator);
  bool ok() const;
  nlohmann::json to_json() const;

 private:
  void check_topics(uint64_t t_us);
  void check_rate_loop(uint64_t t_us, uint64_t wall_us, bool armed, bool imu_now,
                       uint64_t imu_stamp_us, bool motors_now);
  void violation(uint64_t t_us, const std::string& what);

  double motor_max_thrust_n_;
  std::vector<uint64_t> next_generation_;  // per topic x instance
  std::vector<unsigned char> scratch_;
  uint64_t messages_checked_ = 0;
  uint64_t messages_lapped_ = 0;  // overwritten before they could be checked
  uint64_t non_finite_ = 0;
  uint64_t motor_out_of_range_ = 0;
  uint64_t dshot_invalid_ = 0;
  uint32_t dshot_clamps_ = 0;
  uint64_t rate_cycles_ = 0;
  uint64_t rate_misses_ = 0;
  bool lockstep_ = true;
  // Real-time mode: the IMU sample waiting for its answer, and whether one came.
  bool imu_pending_ = false, motors_since_imu_ = false;
  uint64_t imu_wall_us_ = 0, imu_stamp_us_ = 0;
  uint64_t sim_late_imu_samples_ = 0;
  uint64_t queue_misses_ = 0;
  std::vector<std::string> first_violations_;
  bus::Subscription<msg::SensorImu> imu_sub_{0};
  bus::Subscription<msg::MotorThrust> motors_sub_{0};
  bus::Subscription<msg::DshotFrames> dshot_sub_{0};
  bus::Subscription<msg::CommanderStatus> status_sub_{0};
};

}  // namespace apflight::sitl_app
