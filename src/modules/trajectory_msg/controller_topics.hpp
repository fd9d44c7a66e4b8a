// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The topics a trajectory controller module (mpc, baseline_control) publishes, the same for
// every controller so that the commander, the 400 Hz loop and the log treat them alike:
// mpc_command, mpc_status (with the run of consecutive failures the commander's failsafe
// counts), trajectory_reference and mpc_timing.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "apflight/msg/mpc_command.hpp"
#include "apflight/msg/mpc_status.hpp"
#include "apflight/msg/mpc_timing.hpp"
#include "apflight/msg/trajectory_reference.hpp"
#include "bus/topic.hpp"

namespace apflight::trajectory_msg {

class ControllerTopics {
 public:
  // A command from the controller's output: valid only if ok and finite, all zero otherwise
  // (the rate loop then falls back to hover). The caller may add the predicted motor thrusts
  // and attitude before publish().
  static msg::MpcCommand command(uint64_t now_us, uint64_t sample_us, bool ok,
                                 const Eigen::Vector3d& body_rate_radps, double thrust_acc_mps2) {
    msg::MpcCommand c{};
    c.timestamp = now_us;
    c.timestamp_sample = sample_us;
    c.valid = ok && body_rate_radps.allFinite() && std::isfinite(thrust_acc_mps2);
    for (int i = 0; i < 3; ++i) c.angular_velocity_radps[i] = c.valid ? body_rate_radps[i] : 0.0;
    c.thrust_acc_mps2 = c.valid ? thrust_acc_mps2 : 0.0;
    return c;
  }

  void publish(const msg::MpcCommand& c) { command_pub_.publish(c); }

  // No command this cycle (no state, not engaged).
  void publish_invalid_command(uint64_t now_us) {
    publish(command(now_us, 0, false, Eigen::Vector3d::Zero(), 0.0));
  }

  // Publishes m with failure_count: the consecutive cycles with STATUS_FAILED up to this one.
  void publish_status(msg::MpcStatus m) {
    consecutive_failures_ =
        m.status == msg::MpcStatus::STATUS_FAILED ? consecutive_failures_ + 1 : 0;
    m.failure_count = consecutive_failures_;
    status_pub_.publish(m);
  }

  void publish_reference(uint64_t now_us, double time_s, const Eigen::Vector3d& position_m,
                         const Eigen::Vector3d& velocity_mps,
                         const Eigen::Vector3d& acceleration_mps2,
                         const Eigen::Vector3d& lateral_axis, double alpha_rad, uint8_t phase) {
    msg::TrajectoryReference r{};
    r.timestamp = now_us;
    r.time_s = time_s;
    for (int i = 0; i < 3; ++i) {
      r.position_m[i] = position_m[i];
      r.velocity_mps[i] = velocity_mps[i];
      r.acceleration_mps2[i] = acceleration_mps2[i];
      r.lateral_axis[i] = lateral_axis[i];
    }
    r.alpha_rad = alpha_rad;
    r.phase = phase;
    reference_pub_.publish(r);
  }

  void publish(const msg::MpcTiming& t) { timing_pub_.publish(t); }

 private:
  uint32_t consecutive_failures_ = 0;
  bus::Publication<msg::MpcCommand> command_pub_{0};
  bus::Publication<msg::MpcStatus> status_pub_{0};
  bus::Publication<msg::MpcTiming> timing_pub_{0};
  bus::Publication<msg::TrajectoryReference> reference_pub_{0};
};

}  // namespace apflight::trajectory_msg
