// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/invariants.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "apflight/msg/all_finite.hpp"
#include "bus/topic_buffer.hpp"
#include "dshot/dshot_frame.hpp"

namespace apflight::sitl_app {

namespace {
constexpr std::size_t kMaxReported = 10;
constexpr int kMaxInstances = 8;  // msg_gen's bound on MAX_INSTANCES
}  // namespace

InvariantMonitor::InvariantMonitor(double motor_max_thrust_n, bool lockstep)
    : motor_max_thrust_n_(motor_max_thrust_n),
      next_generation_(static_cast<std::size_t>(msg::kTopicCount) * kMaxInstances, 1),
      lockstep_(lockstep) {
  std::size_t biggest = 0;
  for (const msg::TopicMeta& m : msg::kTopicMeta) biggest = std::max(biggest, m.size_bytes);
  scratch_.resize(biggest + 16);
}

void InvariantMonitor::violation(uint64_t t_us, const std::string& what) {
  if (first_violations_.size() < kMaxReported) {
    char t[32];
    std::snprintf(t, sizeof t, "t %.4f s: ", static_cast<double>(t_us) * 1e-6);
    first_violations_.push_back(t + what);
  }
}

void InvariantMonitor::check_topics(uint64_t t_us) {
  for (int id = 0; id < msg::kTopicCount; ++id) {
    const auto tid = static_cast<msg::TopicId>(id);
    const bus::TopicBufferBase& buf = msg::topic_buffer(tid);
    for (int inst = 0; inst < buf.max_instances(); ++inst) {
      uint64_t& next = next_generation_[static_cast<std::size_t>(id) * kMaxInstances + inst];
      const uint64_t newest = buf.generation(inst);
      for (; next <= newest; ++next) {
        if (!buf.copy_generation(inst, next, scratch_.data())) {
          ++messages_lapped_;
          continue;
        }
        ++messages_checked_;
        if (const char* field = msg::first_non_finite(tid, scratch_.data())) {
          ++non_finite_;
          violation(t_us, std::string("non-finite ") + msg::kTopicMeta[id].name + "." + field);
        }
      }
    }
  }
}

void InvariantMonitor::check_rate_loop(uint64_t t_us, uint64_t wall_us, bool armed, bool imu_now,
                                       uint64_t imu_stamp_us, bool motors_now) {
  if (lockstep_) {
    if (!armed || !imu_now) return;
    ++rate_cycles_;
    if (!motors_now) {
      ++rate_misses_;
      violation(t_us, "IMU sample without motor_thrust before the next physics step");
    }
    return;
  }
  motors_since_imu_ = motors_since_imu_ || motors_now;
  if (!armed) imu_pending_ = false;
  if (!armed || !imu_now) return;
  if (imu_pending_) {
    const uint64_t half_period_us = (imu_stamp_us - imu_stamp_us_) / 2;
    if (wall_us - imu_wall_us_ < half_period_us) {
      ++sim_late_imu_samples_;
    } else {
      ++rate_cycles_;
      if (!motors_since_imu_) {
        ++rate_misses_;
        violation(t_us, "IMU sample without motor_thrust before the next IMU sample");
      }
    }
  }
  imu_pending_ = true;
  motors_since_imu_ = false;
  imu_wall_us_ = wall_us;
  imu_stamp_us_ = imu_stamp_us;
}

void InvariantMonitor::step(uint64_t t_us, uint64_t wall_us) {
  check_topics(t_us);
  msg::CommanderStatus st{};
  const bool armed = status_sub_.copy(&st) && st.armed;

  msg::SensorImu imu{};
  bool imu_now = false;
  while (imu_sub_.update(&imu)) imu_now = true;
  msg::MotorThrust am{};
  bool motors_now = false;
  while (motors_sub_.update(&am)) {
    motors_now = true;
    for (float f : am.thrust_n) {
      if (!(f >= 0.0f && static_cast<double>(f) <= motor_max_thrust_n_ + 1e-6)) {
        ++motor_out_of_range_;
        violation(t_us, "motor_thrust thrust " + std::to_string(f) + " N out of range");
      }
    }
  }
  check_rate_loop(t_us, wall_us, armed, imu_now, imu.timestamp_sample, motors_now);
  msg::DshotFrames df{};
  while (dshot_sub_.update(&df)) {
    for (uint16_t frame : df.frame) {
      const auto d = dshot::decode_frame(frame);
      const bool value_ok =
          d && (d->value == dshot::kValueStop || d->value >= dshot::kValueThrottleMin);
      if (!value_ok) {
        ++dshot_invalid_;
        violation(t_us, "invalid DShot frame " + std::to_string(frame));
      }
    }
    if (df.clamp_count != dshot_clamps_) {
      violation(t_us, "dshot_output clamped a motor demand");
      dshot_clamps_ = df.clamp_count;
    }
  }
}

void InvariantMonitor::set_queue_deadline_misses(uint64_t rate_ctrl, uint64_t estimator) {
  queue_misses_ = rate_ctrl + estimator;
}

bool InvariantMonitor::ok() const {
  return non_finite_ == 0 && motor_out_of_range_ == 0 && dshot_invalid_ == 0 &&
         dshot_clamps_ == 0 && rate_misses_ == 0 && queue_misses_ == 0 && messages_lapped_ == 0;
}

nlohmann::json InvariantMonitor::to_json() const {
  return {{"ok", ok()},
          {"messages_checked", messages_checked_},
          {"messages_lapped", messages_lapped_},
          {"non_finite", non_finite_},
          {"motor_out_of_range", motor_out_of_range_},
          {"dshot_invalid", dshot_invalid_},
          {"dshot_clamped", dshot_clamps_},
          {"rate_loop_cycles", rate_cycles_},
          {"rate_loop_misses", rate_misses_},
          {"sim_late_imu_samples", sim_late_imu_samples_},
          {"queue_deadline_misses", queue_misses_},
          {"first_violations", first_violations_}};
}

}  // namespace apflight::sitl_app
