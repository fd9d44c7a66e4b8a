// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The SITL operator: what a pilot with a ground station would do, as a script over the bus.
// arm -> take off to the scenario's hover point -> settle -> upload the trajectory -> start
// the mission -> wait for its end -> settle -> land -> wait for the disarm.
#include <cstdint>
#include <string>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "trajectory/poly_trajectory.hpp"

namespace apflight::sitl_app {

enum class OperatorPhase {
  kWaitEstimate,
  kArm,
  kTakeoff,
  kSettleBeforeMission,
  kMission,
  kSettleAfterMission,
  kLand,
  kDone,
  kFailed
};
const char* to_string(OperatorPhase p);

class FlightOperator {
 public:
  FlightOperator(const trajectory::PolyTrajectory& traj, double takeoff_height_m);
  // Called once per physics step after the firmware ran.
  void step(uint64_t now_us);
  OperatorPhase phase() const { return phase_; }
  bool finished() const {
    return phase_ == OperatorPhase::kDone || phase_ == OperatorPhase::kFailed;
  }
  const std::string& failure() const { return failure_; }
  uint64_t mission_start_us() const { return mission_start_us_; }
  bool in_mission() const { return mission_start_us_ != 0 && !mission_done_; }
  uint8_t nav_state() const { return status_.nav_state; }
  // The vehicle was flown and is back on the ground, disarmed (whatever failsafes intervened).
  bool landed_and_disarmed() const { return landed_and_disarmed_; }
  // Fault injection: the ground station's link (heartbeats, source offboard, at 2 Hz from
  // arming on) goes down or comes back; a firmware failure is requested (CMD_INJECT_FAILURE).
  void set_link_up(bool up) { link_up_ = up; }
  void inject_failure(uint8_t unit, uint8_t type, double cycles);

 private:
  void send(uint16_t command, double param0 = 0.0);
  void send_untracked(msg::VehicleCommand c);
  void heartbeat(uint64_t now_us);
  void enter(OperatorPhase p, uint64_t now_us);
  bool wait_ack(uint64_t now_us);

  const trajectory::PolyTrajectory& traj_;
  double takeoff_height_m_;
  OperatorPhase phase_ = OperatorPhase::kWaitEstimate;
  uint64_t phase_since_us_ = 0;
  uint32_t sequence_ = 0;
  uint32_t pending_seq_ = 0;
  uint16_t pending_cmd_ = 0;
  uint64_t sent_us_ = 0;
  int retries_ = 0;  // of the pending command
  uint64_t mission_start_us_ = 0;
  bool mission_done_ = false;
  bool landed_and_disarmed_ = false;
  bool link_up_ = true;
  uint64_t last_heartbeat_us_ = 0;
  std::string failure_;
  std::string last_refusal_;  // of the pending command; a failure once the retries run out
  msg::CommanderStatus status_{};
  bus::Subscription<msg::CommanderStatus> status_sub_{0};
  bus::Subscription<msg::VehicleState> state_sub_{0};
  bus::Subscription<msg::VehicleCommandAck> ack_sub_{0};
  bus::Publication<msg::VehicleCommand> command_pub_{0};
  bus::Publication<msg::Trajectory> trajectory_pub_{0};
};

}  // namespace apflight::sitl_app
