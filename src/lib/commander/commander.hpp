// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Vehicle state machine (pure logic: status snapshot and commands in, state, events and the
// control request out; the module publishes and logs the events).
//
//   disarmed --arm--> armed --takeoff--> takeoff --(height reached)--> hold --mission--> mission
//   mission --(trajectory complete)--> hold;  takeoff/hold/mission --land--> land
//   land --(landed for auto_disarm_delay_s)--> disarmed;  armed --(idle timeout)--> disarmed
//
// Failsafes, checked every update() in this order (at most one transition per call):
//   estimator invalid (or non-finite position) while airborne   -> land
//   mission: dead reckoning for mission_dead_reckoning_s -> hold (the EKF's dead reckoning is
//            accurate for seconds: a short GNSS outage does not end the mission);
//            MPC status failing -> hold; MPC command stale -> hold;
//            offboard link lost -> link_loss_action (continue, hold or land)
//   hold entered because of the MPC: MPC not healthy (ok and fresh) for
//            mpc_failure_land_timeout_s -> land
//   hold: dead reckoning for dead_reckoning_land_timeout_s -> land
// Take-off and land fly the attitude-level hover controller (it needs no MPC); hold flies the
// MPC's position hold, or the hover controller when hold was entered for an MPC failure (the
// MPC keeps running so that its recovery can be seen). The low-level loop falls back to the
// hover controller on its own whenever an MPC command is stale.
#include <Eigen/Core>
#include <cstdint>
#include <optional>

namespace apflight::commander {

enum class State : std::uint8_t { kDisarmed, kArmed, kTakeoff, kHold, kMission, kLand };
// From the take-off command until the landing disarms: what may not change in the air.
inline bool airborne(State s) {
  return s != State::kDisarmed && s != State::kArmed;
}
// The same from a state's number (as topics carry it); a number of no state is not airborne.
inline bool airborne_code(std::uint8_t state) {
  return state <= static_cast<std::uint8_t>(State::kLand) && airborne(static_cast<State>(state));
}
enum class CommandType : std::uint8_t { kArm, kDisarm, kTakeoff, kMissionStart, kHold, kLand };

struct Command {
  CommandType type = CommandType::kHold;
  bool force = false;  // kDisarm only: disarm even in flight (kill switch)
};

enum class RefuseReason : std::uint8_t {
  kNone,
  kEstimateInvalid,
  kDeadReckoning,
  kAlreadyArmed,
  kNotLanded,
  kNotArmed,
  kAlreadyDisarmed,
  kInFlight,
  kAlreadyAirborne,
  kNotAirborne,
  kNotInHold,
  kAlreadyInState,
  kNoTrajectory,
  kTrajectoryTooFar,
  kMpcNotReady,
};

enum class TransitionReason : std::uint8_t {
  kCommand,
  kForcedDisarm,
  kTakeoffComplete,
  kMissionComplete,
  kEstimatorInvalid,
  kDeadReckoning,
  kDeadReckoningTimeout,
  kMpcFailure,
  kMpcStale,
  kMpcFailureTimeout,
  kOffboardLinkLost,
  kLanded,
  kArmedIdleTimeout,
};

const char* to_string(State s);
const char* to_string(RefuseReason r);
const char* to_string(TransitionReason r);

struct TransitionEvent {
  State from = State::kDisarmed;
  State to = State::kDisarmed;
  TransitionReason reason = TransitionReason::kCommand;
  std::uint64_t time_us = 0;
};

struct CommanderStatus {
  std::uint64_t time_us = 0;  // monotonic
  bool estimate_valid = false;
  bool dead_reckoning = false;  // position integrated without an absolute reference
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  bool mpc_ok = false;             // solver status acceptable
  bool mpc_command_fresh = false;  // latest MPC command younger than its deadline
  bool trajectory_loaded = false;
  Eigen::Vector3d trajectory_start_ned_m = Eigen::Vector3d::Zero();
  bool trajectory_complete = false;  // the active trajectory has ended
  bool offboard_link_alive = false;
  bool landed = false;  // landed detector
};

enum class LinkLossAction : std::uint8_t { kContinue, kHold, kLand };

struct CommanderConfig {
  double takeoff_height_m = 2.0;  // climb above the take-off position
  double takeoff_height_tolerance_m = 0.1;
  double takeoff_climb_speed_mps = 1.0;
  double land_descent_speed_mps = 0.5;
  double max_mission_start_distance_m = 1.0;  // trajectory start to vehicle
  double mpc_failure_land_timeout_s = 5.0;
  double dead_reckoning_land_timeout_s = 10.0;
  double mission_dead_reckoning_s = 8.0;  // dead reckoning this long in a mission -> hold
  LinkLossAction link_loss_action = LinkLossAction::kHold;
  double auto_disarm_delay_s = 1.0;  // landed continuously in land
  // A hold entered from the mission faster than this (a failsafe at cruise speed) is flown by
  // the hover controller, which brakes through the backward transition, and handed to the MPC
  // once the vehicle is slower: the MPC's hold reference is a point at rest, a step it cannot
  // fly from level flight, and a hand-back in the middle of the hover controller's pitch-up
  // tumbles the vehicle.
  double hover_hold_handback_speed_mps = 1.5;
  double armed_idle_disarm_s = 10.0;  // armed without take-off; 0 disables
};

// What the control stack should fly in the current state.
enum class ControlSource : std::uint8_t { kMotorsOff, kIdle, kHover, kMpc };
enum class HoverVertical : std::uint8_t { kHoldAltitude, kVerticalSpeed };
struct ControlRequest {
  ControlSource source = ControlSource::kMotorsOff;
  HoverVertical vertical = HoverVertical::kHoldAltitude;  // kHover only
  double vertical_speed_down_mps = 0.0;                   // kVerticalSpeed: + descends
};

struct CommandResult {
  bool accepted = false;
  RefuseReason reason = RefuseReason::kNone;
  const char* message = "";
  std::optional<TransitionEvent> event;  // set when accepted and the state changed
};

class Commander {
 public:
  Commander() { configure(CommanderConfig{}); }
  // False (configuration unchanged) for negative or non-finite values.
  bool configure(const CommanderConfig& config);

  CommandResult handle_command(const Command& command, const CommanderStatus& status);
  // Phase completion and failsafes; returns the transition it made, if any.
  std::optional<TransitionEvent> update(const CommanderStatus& status);

  State state() const { return state_; }
  ControlRequest control_request() const;
  double takeoff_target_down_m() const { return takeoff_target_down_m_; }
  const CommanderConfig& config() const { return config_; }

 private:
  TransitionEvent transition(State to, TransitionReason reason, std::uint64_t time_us);
  CommandResult refuse(RefuseReason reason) const;

  CommanderConfig config_{};
  State state_ = State::kDisarmed;
  std::uint64_t state_since_us_ = 0;
  double takeoff_target_down_m_ = 0.0;
  bool hold_for_mpc_ = false;  // hold entered by an MPC failsafe
  bool hover_hold_ = false;    // the hover controller flies this hold (see CommanderConfig)
  double speed_mps_ = 0.0;     // of the last update
  std::optional<std::uint64_t> mpc_unhealthy_since_us_;
  std::optional<std::uint64_t> dead_reckoning_since_us_;
  std::optional<std::uint64_t> landed_since_us_;
};

}  // namespace apflight::commander
