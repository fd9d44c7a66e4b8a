// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/flight_operator.hpp"

#include "commander/commander.hpp"
#include "time/clock.hpp"
#include "trajectory_msg/trajectory_msg.hpp"

namespace apflight::sitl_app {

namespace {
constexpr uint64_t kSettleBeforeUs = 3000000;
constexpr uint64_t kSettleAfterUs = 3000000;
// After a failsafe ended the mission, the pilot watches longer before landing, so the
// commander's own escalation (hold -> land after COM_MPC_LAND_T = 5 s) shows in fault tests.
constexpr uint64_t kSettleAfterFailsafeUs = 8000000;
constexpr uint64_t kAckTimeoutUs = 500000;
constexpr uint64_t kTakeoffTimeoutUs = 60000000;
constexpr uint64_t kLandTimeoutUs = 90000000;
constexpr int kMaxRetries = 10;
constexpr uint64_t kHeartbeatPeriodUs = 500000;
using VS = msg::CommanderStatus;
}  // namespace

const char* to_string(OperatorPhase p) {
  switch (p) {
    case OperatorPhase::kWaitEstimate: return "align";
    case OperatorPhase::kArm: return "arm";
    case OperatorPhase::kTakeoff: return "takeoff";
    case OperatorPhase::kSettleBeforeMission: return "hover";
    case OperatorPhase::kMission: return "mission";
    case OperatorPhase::kSettleAfterMission: return "hover";
    case OperatorPhase::kLand: return "land";
    case OperatorPhase::kDone: return "done";
    case OperatorPhase::kFailed: return "failed";
  }
  return "?";
}

FlightOperator::FlightOperator(const trajectory::PolyTrajectory& traj, double takeoff_height_m)
    : traj_(traj), takeoff_height_m_(takeoff_height_m) {}

void FlightOperator::send(uint16_t command, double param0) {
  msg::VehicleCommand c{};
  c.timestamp = time::now_us();
  c.command = command;
  c.param[0] = param0;
  c.sequence = ++sequence_;
  c.source = msg::VehicleCommand::SOURCE_CLI;
  pending_seq_ = c.sequence;
  pending_cmd_ = command;
  sent_us_ = c.timestamp;
  command_pub_.publish(c);
}

// Commands outside the arm/take-off/mission/land script: not waited for.
void FlightOperator::send_untracked(msg::VehicleCommand c) {
  c.timestamp = time::now_us();
  c.sequence = ++sequence_;
  command_pub_.publish(c);
}

void FlightOperator::inject_failure(uint8_t unit, uint8_t type, double cycles) {
  msg::VehicleCommand c{};
  c.command = msg::VehicleCommand::CMD_INJECT_FAILURE;
  c.source = msg::VehicleCommand::SOURCE_CLI;
  c.param[0] = unit;
  c.param[1] = type;
  c.param[2] = cycles;
  send_untracked(c);
}

void FlightOperator::heartbeat(uint64_t now_us) {
  if (!link_up_ || phase_ == OperatorPhase::kWaitEstimate || finished() ||
      now_us - last_heartbeat_us_ < kHeartbeatPeriodUs)
    return;
  msg::VehicleCommand c{};
  c.command = msg::VehicleCommand::CMD_LINK_HEARTBEAT;
  c.source = msg::VehicleCommand::SOURCE_OFFBOARD;
  send_untracked(c);
  last_heartbeat_us_ = now_us;
}

void FlightOperator::enter(OperatorPhase p, uint64_t now_us) {
  phase_ = p;
  phase_since_us_ = now_us;
  retries_ = 0;
  pending_seq_ = 0;
}

// True once the pending command was accepted. A refusal (or no answer) is retried a few times,
// a second apart, because some refusals are transient (estimate not yet valid, MPC warming up).
bool FlightOperator::wait_ack(uint64_t now_us) {
  msg::VehicleCommandAck a{};
  while (ack_sub_.update(&a)) {
    if (a.sequence != pending_seq_) continue;
    if (a.result == msg::VehicleCommandAck::RESULT_ACCEPTED) {
      // A refusal before this acceptance (e.g. arming while the estimate settled) is history,
      // not a failure of the flight.
      pending_seq_ = 0;
      retries_ = 0;
      last_refusal_.clear();
      return true;
    }
    last_refusal_ =
        std::string("command ") + std::to_string(a.command) + " refused: " + a.reason_text;
    sent_us_ = now_us;  // retry after the back-off below
  }
  if (pending_seq_ != 0 && now_us - sent_us_ > kAckTimeoutUs * 2) {
    if (++retries_ > kMaxRetries) {
      failure_ = last_refusal_.empty() ? "no answer to command " + std::to_string(pending_cmd_)
                                       : last_refusal_;
      phase_ = OperatorPhase::kFailed;
      return false;
    }
    send(pending_cmd_, pending_cmd_ == msg::VehicleCommand::CMD_TAKEOFF ? takeoff_height_m_ : 0.0);
  }
  return false;
}

void FlightOperator::step(uint64_t now_us) {
  status_sub_.copy(&status_);
  heartbeat(now_us);
  switch (phase_) {
    case OperatorPhase::kWaitEstimate: {
      msg::VehicleState s{};
      if (state_sub_.copy(&s) && s.attitude_valid && s.velocity_valid && s.position_valid) {
        enter(OperatorPhase::kArm, now_us);
        send(msg::VehicleCommand::CMD_ARM);
      } else if (now_us > 30000000) {
        failure_ = "the estimate never became valid";
        phase_ = OperatorPhase::kFailed;
      }
      break;
    }
    case OperatorPhase::kArm:
      if (wait_ack(now_us)) {
        enter(OperatorPhase::kTakeoff, now_us);
        send(msg::VehicleCommand::CMD_TAKEOFF, takeoff_height_m_);
      }
      break;
    case OperatorPhase::kTakeoff:
      if (pending_seq_ != 0) {
        wait_ack(now_us);
      } else if (status_.nav_state == VS::NAV_HOLD) {
        enter(OperatorPhase::kSettleBeforeMission, now_us);
      } else if (now_us - phase_since_us_ > kTakeoffTimeoutUs) {
        failure_ = "take-off did not complete";
        phase_ = OperatorPhase::kFailed;
      }
      break;
    case OperatorPhase::kSettleBeforeMission:
      if (pending_seq_ != 0) {
        if (wait_ack(now_us)) {
          mission_start_us_ = status_.mission_start_us != 0 ? status_.mission_start_us : now_us;
          enter(OperatorPhase::kMission, now_us);
        }
      } else if (now_us - phase_since_us_ >= kSettleBeforeUs) {
        msg::Trajectory m{};
        if (!trajectory_msg::to_message(traj_, 1, now_us, &m)) {
          failure_ = "trajectory does not fit the message";
          phase_ = OperatorPhase::kFailed;
          break;
        }
        trajectory_pub_.publish(m);
        send(msg::VehicleCommand::CMD_MISSION_START);
      }
      break;
    case OperatorPhase::kMission:
      if (status_.nav_state == VS::NAV_MISSION && status_.mission_start_us != 0) {
        mission_start_us_ = status_.mission_start_us;
      }
      if (status_.nav_state != VS::NAV_MISSION && now_us - phase_since_us_ > 100000) {
        mission_done_ = true;
        if (!status_.mission_complete) {
          failure_ =
              std::string("mission ended early (commander failsafe: ") +
              commander::to_string(static_cast<commander::TransitionReason>(status_.last_reason)) +
              ")";
        }
        enter(OperatorPhase::kSettleAfterMission, now_us);
      }
      break;
    case OperatorPhase::kSettleAfterMission:
      if (pending_seq_ != 0) {
        if (wait_ack(now_us)) enter(OperatorPhase::kLand, now_us);
      } else if (now_us - phase_since_us_ >=
                     (status_.mission_complete ? kSettleAfterUs : kSettleAfterFailsafeUs) ||
                 status_.nav_state == VS::NAV_LAND) {
        if (status_.nav_state == VS::NAV_LAND) {
          enter(OperatorPhase::kLand, now_us);
        } else {
          send(msg::VehicleCommand::CMD_LAND);
        }
      }
      break;
    case OperatorPhase::kLand:
      if (status_.nav_state == VS::NAV_DISARMED) {
        landed_and_disarmed_ = true;
        phase_ = failure_.empty() ? OperatorPhase::kDone : OperatorPhase::kFailed;
      } else if (now_us - phase_since_us_ > kLandTimeoutUs) {
        failure_ = "landing did not complete";
        phase_ = OperatorPhase::kFailed;
      }
      break;
    case OperatorPhase::kDone:
    case OperatorPhase::kFailed: break;
  }
}

}  // namespace apflight::sitl_app
