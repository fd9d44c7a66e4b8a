// SPDX-License-Identifier: BSD-3-Clause
#include "commander/commander.hpp"

#include <cmath>

namespace apflight::commander {
namespace {

double elapsed_s(std::uint64_t since_us, std::uint64_t now_us) {
  return now_us > since_us ? static_cast<double>(now_us - since_us) * 1e-6 : 0.0;
}

bool estimate_usable(const CommanderStatus& s) {
  return s.estimate_valid && s.position_ned_m.allFinite();
}

// Track how long a condition has held continuously.
void track(std::optional<std::uint64_t>& since, bool condition, std::uint64_t now_us) {
  if (!condition) {
    since.reset();
  } else if (!since) {
    since = now_us;
  }
}

}  // namespace

const char* to_string(State s) {
  switch (s) {
    case State::kDisarmed: return "disarmed";
    case State::kArmed: return "armed";
    case State::kTakeoff: return "takeoff";
    case State::kHold: return "hold";
    case State::kMission: return "mission";
    case State::kLand: return "land";
  }
  return "unknown";
}

const char* to_string(RefuseReason r) {
  switch (r) {
    case RefuseReason::kNone: return "accepted";
    case RefuseReason::kEstimateInvalid: return "state estimate invalid";
    case RefuseReason::kDeadReckoning: return "estimator is dead reckoning";
    case RefuseReason::kAlreadyArmed: return "already armed";
    case RefuseReason::kNotLanded: return "vehicle not landed";
    case RefuseReason::kNotArmed: return "not armed";
    case RefuseReason::kAlreadyDisarmed: return "already disarmed";
    case RefuseReason::kInFlight: return "in flight (use force to disarm)";
    case RefuseReason::kAlreadyAirborne: return "already airborne";
    case RefuseReason::kNotAirborne: return "not airborne";
    case RefuseReason::kNotInHold: return "mission can only start from hold";
    case RefuseReason::kAlreadyInState: return "already in the requested state";
    case RefuseReason::kNoTrajectory: return "no trajectory loaded";
    case RefuseReason::kTrajectoryTooFar: return "trajectory start too far from the vehicle";
    case RefuseReason::kMpcNotReady: return "MPC not ready";
  }
  return "unknown";
}

const char* to_string(TransitionReason r) {
  switch (r) {
    case TransitionReason::kCommand: return "command";
    case TransitionReason::kForcedDisarm: return "forced disarm";
    case TransitionReason::kTakeoffComplete: return "take-off height reached";
    case TransitionReason::kMissionComplete: return "mission complete";
    case TransitionReason::kEstimatorInvalid: return "failsafe: estimator invalid";
    case TransitionReason::kDeadReckoning: return "failsafe: dead reckoning";
    case TransitionReason::kDeadReckoningTimeout: return "failsafe: dead reckoning timeout";
    case TransitionReason::kMpcFailure: return "failsafe: MPC failure";
    case TransitionReason::kMpcStale: return "failsafe: MPC command stale";
    case TransitionReason::kMpcFailureTimeout: return "failsafe: MPC not recovered";
    case TransitionReason::kOffboardLinkLost: return "failsafe: offboard link lost";
    case TransitionReason::kLanded: return "landed: auto-disarm";
    case TransitionReason::kArmedIdleTimeout: return "armed idle timeout";
  }
  return "unknown";
}

bool Commander::configure(const CommanderConfig& c) {
  const double values[] = {c.takeoff_height_m,
                           c.takeoff_height_tolerance_m,
                           c.takeoff_climb_speed_mps,
                           c.land_descent_speed_mps,
                           c.max_mission_start_distance_m,
                           c.mpc_failure_land_timeout_s,
                           c.dead_reckoning_land_timeout_s,
                           c.mission_dead_reckoning_s,
                           c.auto_disarm_delay_s,
                           c.armed_idle_disarm_s,
                           c.hover_hold_handback_speed_mps};
  for (double v : values)
    if (!std::isfinite(v) || v < 0.0) return false;
  if (c.takeoff_climb_speed_mps <= 0.0 || c.land_descent_speed_mps <= 0.0) return false;
  config_ = c;
  return true;
}

TransitionEvent Commander::transition(State to, TransitionReason reason, std::uint64_t time_us) {
  const TransitionEvent e{state_, to, reason, time_us};
  state_ = to;
  state_since_us_ = time_us;
  hold_for_mpc_ = to == State::kHold && (reason == TransitionReason::kMpcFailure ||
                                         reason == TransitionReason::kMpcStale);
  hover_hold_ = to == State::kHold &&
                (hold_for_mpc_ ||
                 (e.from == State::kMission && speed_mps_ > config_.hover_hold_handback_speed_mps));
  mpc_unhealthy_since_us_.reset();
  if (hold_for_mpc_) mpc_unhealthy_since_us_ = time_us;
  return e;
}

CommandResult Commander::refuse(RefuseReason reason) const {
  CommandResult r;
  r.accepted = false;
  r.reason = reason;
  r.message = to_string(reason);
  return r;
}

CommandResult Commander::handle_command(const Command& cmd, const CommanderStatus& s) {
  const auto accept = [&](State to, TransitionReason why = TransitionReason::kCommand) {
    CommandResult r;
    r.accepted = true;
    r.message = to_string(RefuseReason::kNone);
    r.event = transition(to, why, s.time_us);
    return r;
  };
  switch (cmd.type) {
    case CommandType::kArm:
      if (state_ != State::kDisarmed) return refuse(RefuseReason::kAlreadyArmed);
      if (!estimate_usable(s)) return refuse(RefuseReason::kEstimateInvalid);
      if (s.dead_reckoning) return refuse(RefuseReason::kDeadReckoning);
      if (!s.landed) return refuse(RefuseReason::kNotLanded);
      return accept(State::kArmed);

    case CommandType::kDisarm:
      if (state_ == State::kDisarmed) return refuse(RefuseReason::kAlreadyDisarmed);
      if (state_ == State::kArmed || (state_ == State::kLand && s.landed))
        return accept(State::kDisarmed);
      if (cmd.force) return accept(State::kDisarmed, TransitionReason::kForcedDisarm);
      return refuse(RefuseReason::kInFlight);

    case CommandType::kTakeoff:
      if (state_ == State::kDisarmed) return refuse(RefuseReason::kNotArmed);
      if (airborne(state_)) return refuse(RefuseReason::kAlreadyAirborne);
      if (!estimate_usable(s)) return refuse(RefuseReason::kEstimateInvalid);
      if (s.dead_reckoning) return refuse(RefuseReason::kDeadReckoning);
      takeoff_target_down_m_ = s.position_ned_m.z() - config_.takeoff_height_m;
      return accept(State::kTakeoff);

    case CommandType::kMissionStart: {
      if (!airborne(state_)) return refuse(RefuseReason::kNotAirborne);
      if (state_ == State::kMission) return refuse(RefuseReason::kAlreadyInState);
      if (state_ != State::kHold) return refuse(RefuseReason::kNotInHold);
      if (!s.trajectory_loaded) return refuse(RefuseReason::kNoTrajectory);
      if (!estimate_usable(s)) return refuse(RefuseReason::kEstimateInvalid);
      if (s.dead_reckoning) return refuse(RefuseReason::kDeadReckoning);
      const double distance = (s.trajectory_start_ned_m - s.position_ned_m).norm();
      if (!(distance <= config_.max_mission_start_distance_m))
        return refuse(RefuseReason::kTrajectoryTooFar);
      if (!s.mpc_ok) return refuse(RefuseReason::kMpcNotReady);
      return accept(State::kMission);
    }

    case CommandType::kHold:
      if (!airborne(state_)) return refuse(RefuseReason::kNotAirborne);
      if (state_ == State::kHold) return refuse(RefuseReason::kAlreadyInState);
      if (!estimate_usable(s)) return refuse(RefuseReason::kEstimateInvalid);  // landing stays
      return accept(State::kHold);

    case CommandType::kLand:
      if (!airborne(state_)) return refuse(RefuseReason::kNotAirborne);
      if (state_ == State::kLand) return refuse(RefuseReason::kAlreadyInState);
      return accept(State::kLand);
  }
  return refuse(RefuseReason::kNone);  // unreachable: every command type is handled above
}

std::optional<TransitionEvent> Commander::update(const CommanderStatus& s) {
  const std::uint64_t now = s.time_us;
  track(dead_reckoning_since_us_, s.dead_reckoning, now);
  track(landed_since_us_, s.landed, now);
  const bool mpc_healthy = s.mpc_ok && s.mpc_command_fresh;
  speed_mps_ = s.velocity_ned_mps.allFinite() ? s.velocity_ned_mps.norm() : 0.0;
  const bool slow = speed_mps_ <= config_.hover_hold_handback_speed_mps;

  if (airborne(state_) && state_ != State::kLand && !estimate_usable(s)) {
    return transition(State::kLand, TransitionReason::kEstimatorInvalid, now);
  }

  switch (state_) {
    case State::kDisarmed: break;

    case State::kArmed:
      if (config_.armed_idle_disarm_s > 0.0 &&
          elapsed_s(state_since_us_, now) >= config_.armed_idle_disarm_s) {
        return transition(State::kDisarmed, TransitionReason::kArmedIdleTimeout, now);
      }
      break;

    case State::kTakeoff:
      if (s.position_ned_m.z() <= takeoff_target_down_m_ + config_.takeoff_height_tolerance_m) {
        return transition(State::kHold, TransitionReason::kTakeoffComplete, now);
      }
      break;

    case State::kMission:
      if (dead_reckoning_since_us_ &&
          elapsed_s(*dead_reckoning_since_us_, now) >= config_.mission_dead_reckoning_s) {
        return transition(State::kHold, TransitionReason::kDeadReckoning, now);
      }
      if (!s.mpc_ok) return transition(State::kHold, TransitionReason::kMpcFailure, now);
      if (!s.mpc_command_fresh) return transition(State::kHold, TransitionReason::kMpcStale, now);
      if (!s.offboard_link_alive) {
        if (config_.link_loss_action == LinkLossAction::kHold) {
          return transition(State::kHold, TransitionReason::kOffboardLinkLost, now);
        }
        if (config_.link_loss_action == LinkLossAction::kLand) {
          return transition(State::kLand, TransitionReason::kOffboardLinkLost, now);
        }
      }
      if (s.trajectory_complete)
        return transition(State::kHold, TransitionReason::kMissionComplete, now);
      break;

    case State::kHold:
      if (hold_for_mpc_) {
        track(mpc_unhealthy_since_us_, !mpc_healthy, now);
        if (mpc_healthy) {
          // Recovered: stay in hold (the operator restarts the mission); the MPC takes over
          // once the hover controller has braked.
          if (slow) hold_for_mpc_ = hover_hold_ = false;
        } else if (elapsed_s(*mpc_unhealthy_since_us_, now) >= config_.mpc_failure_land_timeout_s) {
          return transition(State::kLand, TransitionReason::kMpcFailureTimeout, now);
        }
      } else if (hover_hold_ && slow) {
        hover_hold_ = false;
      }
      if (dead_reckoning_since_us_ &&
          elapsed_s(*dead_reckoning_since_us_, now) >= config_.dead_reckoning_land_timeout_s) {
        return transition(State::kLand, TransitionReason::kDeadReckoningTimeout, now);
      }
      break;

    case State::kLand:
      if (landed_since_us_ && elapsed_s(*landed_since_us_, now) >= config_.auto_disarm_delay_s) {
        return transition(State::kDisarmed, TransitionReason::kLanded, now);
      }
      break;
  }
  return std::nullopt;
}

ControlRequest Commander::control_request() const {
  ControlRequest r;
  switch (state_) {
    case State::kDisarmed: r.source = ControlSource::kMotorsOff; break;
    case State::kArmed: r.source = ControlSource::kIdle; break;
    case State::kTakeoff:
      r.source = ControlSource::kHover;
      r.vertical = HoverVertical::kVerticalSpeed;
      r.vertical_speed_down_mps = -config_.takeoff_climb_speed_mps;
      break;
    case State::kHold:
      // The MPC holds position; after an MPC failure, and while braking from cruise speed, the
      // hover controller does.
      r.source = hover_hold_ ? ControlSource::kHover : ControlSource::kMpc;
      break;
    case State::kMission: r.source = ControlSource::kMpc; break;
    case State::kLand:
      r.source = ControlSource::kHover;
      r.vertical = HoverVertical::kVerticalSpeed;
      r.vertical_speed_down_mps = config_.land_descent_speed_mps;
      break;
  }
  return r;
}

}  // namespace apflight::commander
