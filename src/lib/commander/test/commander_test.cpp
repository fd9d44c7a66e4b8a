// SPDX-License-Identifier: BSD-3-Clause
#include "commander/commander.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <vector>

using namespace apflight::commander;

namespace {

constexpr std::uint64_t kSecond = 1'000'000;

CommanderStatus nominal(std::uint64_t t_us = 0) {
  CommanderStatus s;
  s.time_us = t_us;
  s.estimate_valid = true;
  s.position_ned_m = {0.0, 0.0, 0.0};
  s.mpc_ok = true;
  s.mpc_command_fresh = true;
  s.trajectory_loaded = true;
  s.trajectory_start_ned_m = {0.3, 0.0, -2.0};
  s.offboard_link_alive = true;
  s.landed = true;
  return s;
}

void expect_event(const std::optional<TransitionEvent>& e, State from, State to,
                  TransitionReason why) {
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->from, from) << to_string(e->from);
  EXPECT_EQ(e->to, to) << to_string(e->to);
  EXPECT_EQ(e->reason, why) << to_string(e->reason);
}

// Drives a commander to `target` through the nominal sequence; returns the status used last.
CommanderStatus drive_to(Commander& c, State target) {
  CommanderStatus s = nominal();
  if (target == State::kDisarmed) return s;
  EXPECT_TRUE(c.handle_command({CommandType::kArm}, s).accepted);
  if (target == State::kArmed) return s;
  EXPECT_TRUE(c.handle_command({CommandType::kTakeoff}, s).accepted);
  s.landed = false;
  if (target == State::kTakeoff) return s;
  s.position_ned_m.z() = -2.0;
  s.time_us += kSecond;
  expect_event(c.update(s), State::kTakeoff, State::kHold, TransitionReason::kTakeoffComplete);
  if (target == State::kHold) return s;
  if (target == State::kMission) {
    EXPECT_TRUE(c.handle_command({CommandType::kMissionStart}, s).accepted);
    return s;
  }
  EXPECT_TRUE(c.handle_command({CommandType::kLand}, s).accepted);  // kLand
  return s;
}

}  // namespace

TEST(Commander, NominalFlightSequence) {
  Commander c;
  CommanderStatus s = nominal();
  EXPECT_EQ(c.control_request().source, ControlSource::kMotorsOff);
  auto r = c.handle_command({CommandType::kArm}, s);
  ASSERT_TRUE(r.accepted);
  expect_event(r.event, State::kDisarmed, State::kArmed, TransitionReason::kCommand);
  EXPECT_EQ(c.control_request().source, ControlSource::kIdle);

  s.time_us = 2 * kSecond;
  r = c.handle_command({CommandType::kTakeoff}, s);
  expect_event(r.event, State::kArmed, State::kTakeoff, TransitionReason::kCommand);
  EXPECT_EQ(r.event->time_us, 2 * kSecond);
  EXPECT_DOUBLE_EQ(c.takeoff_target_down_m(), -2.0);
  auto req = c.control_request();
  EXPECT_EQ(req.source, ControlSource::kHover);
  EXPECT_EQ(req.vertical, HoverVertical::kVerticalSpeed);
  EXPECT_DOUBLE_EQ(req.vertical_speed_down_mps, -1.0);  // climbing

  s.landed = false;
  s.position_ned_m.z() = -1.5;  // not yet
  EXPECT_FALSE(c.update(s).has_value());
  s.position_ned_m.z() = -1.95;  // within tolerance
  expect_event(c.update(s), State::kTakeoff, State::kHold, TransitionReason::kTakeoffComplete);
  EXPECT_EQ(c.control_request().source, ControlSource::kMpc);  // the MPC holds position

  r = c.handle_command({CommandType::kMissionStart}, s);
  expect_event(r.event, State::kHold, State::kMission, TransitionReason::kCommand);
  EXPECT_EQ(c.control_request().source, ControlSource::kMpc);
  EXPECT_FALSE(c.update(s).has_value());
  s.trajectory_complete = true;
  expect_event(c.update(s), State::kMission, State::kHold, TransitionReason::kMissionComplete);

  r = c.handle_command({CommandType::kLand}, s);
  expect_event(r.event, State::kHold, State::kLand, TransitionReason::kCommand);
  req = c.control_request();
  EXPECT_EQ(req.vertical, HoverVertical::kVerticalSpeed);
  EXPECT_DOUBLE_EQ(req.vertical_speed_down_mps, 0.5);

  s.landed = true;
  s.time_us = 10 * kSecond;
  EXPECT_FALSE(c.update(s).has_value());  // landed, but not yet for auto_disarm_delay_s
  s.time_us = 10 * kSecond + kSecond / 2;
  EXPECT_FALSE(c.update(s).has_value());
  s.time_us = 11 * kSecond;
  expect_event(c.update(s), State::kLand, State::kDisarmed, TransitionReason::kLanded);
  EXPECT_EQ(c.control_request().source, ControlSource::kMotorsOff);
}

struct RefusalCase {
  const char* name;
  State state;
  CommandType command;
  std::function<void(CommanderStatus&)> tweak;
  RefuseReason expected;
};

TEST(Commander, EveryRefusedCommand) {
  const auto none = [](CommanderStatus&) {};
  const std::vector<RefusalCase> cases = {
      {"arm when armed", State::kArmed, CommandType::kArm, none, RefuseReason::kAlreadyArmed},
      {"arm in flight", State::kHold, CommandType::kArm, none, RefuseReason::kAlreadyArmed},
      {"arm invalid estimate", State::kDisarmed, CommandType::kArm,
       [](CommanderStatus& s) { s.estimate_valid = false; }, RefuseReason::kEstimateInvalid},
      {"arm NaN position", State::kDisarmed, CommandType::kArm,
       [](CommanderStatus& s) { s.position_ned_m.x() = std::numeric_limits<double>::quiet_NaN(); },
       RefuseReason::kEstimateInvalid},
      {"arm dead reckoning", State::kDisarmed, CommandType::kArm,
       [](CommanderStatus& s) { s.dead_reckoning = true; }, RefuseReason::kDeadReckoning},
      {"arm not landed", State::kDisarmed, CommandType::kArm,
       [](CommanderStatus& s) { s.landed = false; }, RefuseReason::kNotLanded},
      {"disarm when disarmed", State::kDisarmed, CommandType::kDisarm, none,
       RefuseReason::kAlreadyDisarmed},
      {"disarm in takeoff", State::kTakeoff, CommandType::kDisarm, none, RefuseReason::kInFlight},
      {"disarm in hold", State::kHold, CommandType::kDisarm, none, RefuseReason::kInFlight},
      {"disarm in mission", State::kMission, CommandType::kDisarm, none, RefuseReason::kInFlight},
      {"disarm landing, not landed", State::kLand, CommandType::kDisarm, none,
       RefuseReason::kInFlight},
      {"takeoff disarmed", State::kDisarmed, CommandType::kTakeoff, none, RefuseReason::kNotArmed},
      {"takeoff in hold", State::kHold, CommandType::kTakeoff, none,
       RefuseReason::kAlreadyAirborne},
      {"takeoff in takeoff", State::kTakeoff, CommandType::kTakeoff, none,
       RefuseReason::kAlreadyAirborne},
      {"takeoff invalid estimate", State::kArmed, CommandType::kTakeoff,
       [](CommanderStatus& s) { s.estimate_valid = false; }, RefuseReason::kEstimateInvalid},
      {"takeoff dead reckoning", State::kArmed, CommandType::kTakeoff,
       [](CommanderStatus& s) { s.dead_reckoning = true; }, RefuseReason::kDeadReckoning},
      {"mission disarmed", State::kDisarmed, CommandType::kMissionStart, none,
       RefuseReason::kNotAirborne},
      {"mission armed", State::kArmed, CommandType::kMissionStart, none,
       RefuseReason::kNotAirborne},
      {"mission in takeoff", State::kTakeoff, CommandType::kMissionStart, none,
       RefuseReason::kNotInHold},
      {"mission in land", State::kLand, CommandType::kMissionStart, none, RefuseReason::kNotInHold},
      {"mission in mission", State::kMission, CommandType::kMissionStart, none,
       RefuseReason::kAlreadyInState},
      {"mission no trajectory", State::kHold, CommandType::kMissionStart,
       [](CommanderStatus& s) { s.trajectory_loaded = false; }, RefuseReason::kNoTrajectory},
      {"mission start too far", State::kHold, CommandType::kMissionStart,
       [](CommanderStatus& s) {
         s.trajectory_start_ned_m = {0.0, 1.2, -2.0};
       },
       RefuseReason::kTrajectoryTooFar},
      {"mission NaN start", State::kHold, CommandType::kMissionStart,
       [](CommanderStatus& s) {
         s.trajectory_start_ned_m.z() = std::numeric_limits<double>::quiet_NaN();
       },
       RefuseReason::kTrajectoryTooFar},
      {"mission dead reckoning", State::kHold, CommandType::kMissionStart,
       [](CommanderStatus& s) { s.dead_reckoning = true; }, RefuseReason::kDeadReckoning},
      {"mission invalid estimate", State::kHold, CommandType::kMissionStart,
       [](CommanderStatus& s) { s.estimate_valid = false; }, RefuseReason::kEstimateInvalid},
      {"mission MPC not ready", State::kHold, CommandType::kMissionStart,
       [](CommanderStatus& s) { s.mpc_ok = false; }, RefuseReason::kMpcNotReady},
      {"hold disarmed", State::kDisarmed, CommandType::kHold, none, RefuseReason::kNotAirborne},
      {"hold armed", State::kArmed, CommandType::kHold, none, RefuseReason::kNotAirborne},
      {"hold in hold", State::kHold, CommandType::kHold, none, RefuseReason::kAlreadyInState},
      {"hold from land, invalid estimate", State::kLand, CommandType::kHold,
       [](CommanderStatus& s) { s.estimate_valid = false; }, RefuseReason::kEstimateInvalid},
      {"land disarmed", State::kDisarmed, CommandType::kLand, none, RefuseReason::kNotAirborne},
      {"land armed", State::kArmed, CommandType::kLand, none, RefuseReason::kNotAirborne},
      {"land in land", State::kLand, CommandType::kLand, none, RefuseReason::kAlreadyInState},
  };
  for (const auto& tc : cases) {
    Commander c;
    CommanderStatus s = drive_to(c, tc.state);
    ASSERT_EQ(c.state(), tc.state) << tc.name;
    tc.tweak(s);
    const auto r = c.handle_command({tc.command}, s);
    EXPECT_FALSE(r.accepted) << tc.name;
    EXPECT_EQ(r.reason, tc.expected) << tc.name << ": got " << to_string(r.reason);
    EXPECT_STREQ(r.message, to_string(tc.expected)) << tc.name;
    EXPECT_FALSE(r.event.has_value()) << tc.name;
    EXPECT_EQ(c.state(), tc.state) << tc.name << ": a refused command changed the state";
  }
}

TEST(Commander, AcceptedCommandsFromEveryState) {
  struct Case {
    State from;
    CommandType cmd;
    State to;
  };
  const Case cases[] = {
      {State::kArmed, CommandType::kDisarm, State::kDisarmed},
      {State::kTakeoff, CommandType::kHold, State::kHold},
      {State::kTakeoff, CommandType::kLand, State::kLand},
      {State::kMission, CommandType::kHold, State::kHold},
      {State::kMission, CommandType::kLand, State::kLand},
      {State::kLand, CommandType::kHold, State::kHold},
      {State::kHold, CommandType::kLand, State::kLand},
  };
  for (const auto& tc : cases) {
    Commander c;
    const CommanderStatus s = drive_to(c, tc.from);
    const auto r = c.handle_command({tc.cmd}, s);
    ASSERT_TRUE(r.accepted) << to_string(tc.from) << " -> " << to_string(tc.to) << ": "
                            << r.message;
    expect_event(r.event, tc.from, tc.to, TransitionReason::kCommand);
  }
  // disarm when landed in land; forced disarm in flight
  Commander c;
  CommanderStatus s = drive_to(c, State::kLand);
  s.landed = true;
  expect_event(c.handle_command({CommandType::kDisarm}, s).event, State::kLand, State::kDisarmed,
               TransitionReason::kCommand);
  Commander k;
  s = drive_to(k, State::kMission);
  expect_event(k.handle_command({CommandType::kDisarm, true}, s).event, State::kMission,
               State::kDisarmed, TransitionReason::kForcedDisarm);
}

TEST(Commander, MpcFailureHoldsThenLandsAfterTimeout) {
  Commander c;
  CommanderStatus s = drive_to(c, State::kMission);
  s.mpc_ok = false;
  s.time_us = 5 * kSecond;
  expect_event(c.update(s), State::kMission, State::kHold, TransitionReason::kMpcFailure);
  EXPECT_EQ(c.control_request().source, ControlSource::kHover);
  s.time_us = 9 * kSecond;  // 4 s < 5 s timeout
  EXPECT_FALSE(c.update(s).has_value());
  s.time_us = 10 * kSecond;
  expect_event(c.update(s), State::kHold, State::kLand, TransitionReason::kMpcFailureTimeout);
}

TEST(Commander, MpcRecoveryInHoldCancelsTheLandTimeout) {
  Commander c;
  CommanderStatus s = drive_to(c, State::kMission);
  s.mpc_command_fresh = false;
  s.time_us = 5 * kSecond;
  expect_event(c.update(s), State::kMission, State::kHold, TransitionReason::kMpcStale);
  s.time_us = 7 * kSecond;
  s.mpc_command_fresh = true;  // recovered
  EXPECT_FALSE(c.update(s).has_value());
  s.time_us = 30 * kSecond;
  s.mpc_command_fresh = false;  // not flying the MPC any more: no reason to land
  EXPECT_FALSE(c.update(s).has_value());
  EXPECT_EQ(c.state(), State::kHold);
  // an operator-commanded hold never lands because of the MPC either
  Commander d;
  s = drive_to(d, State::kMission);
  ASSERT_TRUE(d.handle_command({CommandType::kHold}, s).accepted);
  s.mpc_ok = false;
  s.time_us = 60 * kSecond;
  EXPECT_FALSE(d.update(s).has_value());
}

TEST(Commander, EstimatorInvalidLandsFromEveryAirborneState) {
  for (State st : {State::kTakeoff, State::kHold, State::kMission}) {
    Commander c;
    CommanderStatus s = drive_to(c, st);
    s.estimate_valid = false;
    expect_event(c.update(s), st, State::kLand, TransitionReason::kEstimatorInvalid);
  }
  Commander c;
  CommanderStatus s = drive_to(c, State::kHold);
  s.position_ned_m.z() = std::numeric_limits<double>::infinity();
  expect_event(c.update(s), State::kHold, State::kLand, TransitionReason::kEstimatorInvalid);
  EXPECT_FALSE(c.update(s).has_value());  // already landing: stays
  // on the ground it does nothing (arming is refused instead)
  Commander g;
  s = drive_to(g, State::kArmed);
  s.estimate_valid = false;
  EXPECT_FALSE(g.update(s).has_value());
}

TEST(Commander, DeadReckoningContinuesThenHoldsThenLands) {
  Commander c;
  CommanderStatus s = drive_to(c, State::kMission);
  s.dead_reckoning = true;
  s.time_us = 3 * kSecond;
  EXPECT_FALSE(c.update(s).has_value());  // a short outage does not end the mission
  s.time_us = 10 * kSecond;
  EXPECT_FALSE(c.update(s).has_value());
  s.time_us = 11 * kSecond;  // 8 s of dead reckoning in the mission
  expect_event(c.update(s), State::kMission, State::kHold, TransitionReason::kDeadReckoning);
  s.time_us = 12 * kSecond;
  EXPECT_FALSE(c.update(s).has_value());
  s.time_us = 13 * kSecond;  // 10 s of dead reckoning
  expect_event(c.update(s), State::kHold, State::kLand, TransitionReason::kDeadReckoningTimeout);
}

TEST(Commander, GnssReturnBeforeTheTimeoutKeepsTheMission) {
  Commander c;
  CommanderStatus s = drive_to(c, State::kMission);
  s.dead_reckoning = true;
  s.time_us = 5 * kSecond;
  EXPECT_FALSE(c.update(s).has_value());
  s.dead_reckoning = false;
  s.time_us = 6 * kSecond;
  EXPECT_FALSE(c.update(s).has_value());
  s.dead_reckoning = true;
  s.time_us = 12 * kSecond;  // a new outage starts its own count
  EXPECT_FALSE(c.update(s).has_value());
  EXPECT_EQ(c.state(), State::kMission);
}

TEST(Commander, OffboardLinkLossFollowsTheParameter) {
  const std::pair<LinkLossAction, State> cases[] = {
      {LinkLossAction::kContinue, State::kMission},
      {LinkLossAction::kHold, State::kHold},
      {LinkLossAction::kLand, State::kLand},
  };
  for (const auto& [action, expected] : cases) {
    Commander c;
    CommanderConfig cfg;
    cfg.link_loss_action = action;
    ASSERT_TRUE(c.configure(cfg));
    CommanderStatus s = drive_to(c, State::kMission);
    s.offboard_link_alive = false;
    const auto e = c.update(s);
    EXPECT_EQ(c.state(), expected);
    if (expected == State::kMission) {
      EXPECT_FALSE(e.has_value());
    } else {
      expect_event(e, State::kMission, expected, TransitionReason::kOffboardLinkLost);
    }
  }
  // outside a mission the link does not matter
  Commander h;
  CommanderStatus s = drive_to(h, State::kHold);
  s.offboard_link_alive = false;
  EXPECT_FALSE(h.update(s).has_value());
}

// A hold entered at cruise speed is a step to rest the MPC cannot fly: the hover controller
// brakes first and hands over below hover_hold_handback_speed_mps. After an MPC failure the
// recovered MPC also waits for that.
TEST(Commander, HoldAtCruiseSpeedIsFlownByTheHoverControllerUntilBraked) {
  {
    Commander c;
    CommanderStatus s = drive_to(c, State::kMission);
    s.velocity_ned_mps = {12.0, 0.0, 0.0};
    ASSERT_FALSE(c.update(s).has_value());
    s.offboard_link_alive = false;
    expect_event(c.update(s), State::kMission, State::kHold, TransitionReason::kOffboardLinkLost);
    EXPECT_EQ(c.control_request().source, ControlSource::kHover);
    s.velocity_ned_mps = {4.0, 0.0, 0.0};
    EXPECT_FALSE(c.update(s).has_value());
    EXPECT_EQ(c.control_request().source, ControlSource::kHover);
    s.velocity_ned_mps = {1.0, 0.0, 0.0};
    EXPECT_FALSE(c.update(s).has_value());
    EXPECT_EQ(c.control_request().source, ControlSource::kMpc);
    s.velocity_ned_mps = {3.0, 0.0, 0.0};  // handed over for good
    EXPECT_FALSE(c.update(s).has_value());
    EXPECT_EQ(c.control_request().source, ControlSource::kMpc);
  }
  {
    Commander c;
    CommanderStatus s = drive_to(c, State::kMission);
    s.velocity_ned_mps = {0.0, 12.0, 0.0};
    s.mpc_ok = false;
    s.time_us = 5 * kSecond;
    expect_event(c.update(s), State::kMission, State::kHold, TransitionReason::kMpcFailure);
    s.mpc_ok = true;  // recovered after one cycle, still fast
    s.time_us += 20000;
    EXPECT_FALSE(c.update(s).has_value());
    EXPECT_EQ(c.control_request().source, ControlSource::kHover);
    s.velocity_ned_mps = {0.0, 0.5, 0.0};
    s.time_us += kSecond;
    EXPECT_FALSE(c.update(s).has_value());
    EXPECT_EQ(c.control_request().source, ControlSource::kMpc);
  }
  {
    // The mission's end (at rest) and a hold at low speed stay with the MPC.
    Commander c;
    CommanderStatus s = drive_to(c, State::kMission);
    s.velocity_ned_mps = {0.5, 0.0, 0.0};
    s.trajectory_complete = true;
    expect_event(c.update(s), State::kMission, State::kHold, TransitionReason::kMissionComplete);
    EXPECT_EQ(c.control_request().source, ControlSource::kMpc);
  }
}

TEST(Commander, FailsafePriorityOneTransitionPerUpdate) {
  Commander c;
  CommanderStatus s = drive_to(c, State::kMission);
  s.estimate_valid = false;  // the estimator outranks the MPC and the link
  s.mpc_ok = false;
  s.offboard_link_alive = false;
  s.trajectory_complete = true;
  expect_event(c.update(s), State::kMission, State::kLand, TransitionReason::kEstimatorInvalid);
  Commander d;
  s = drive_to(d, State::kMission);
  s.mpc_ok = false;
  s.trajectory_complete = true;
  expect_event(d.update(s), State::kMission, State::kHold, TransitionReason::kMpcFailure);
}

TEST(Commander, ArmedIdleTimeoutDisarms) {
  Commander c;
  CommanderStatus s = drive_to(c, State::kArmed);
  s.time_us = 9 * kSecond;
  EXPECT_FALSE(c.update(s).has_value());
  s.time_us = 10 * kSecond;
  expect_event(c.update(s), State::kArmed, State::kDisarmed, TransitionReason::kArmedIdleTimeout);
  CommanderConfig cfg;
  cfg.armed_idle_disarm_s = 0.0;  // disabled
  Commander d;
  ASSERT_TRUE(d.configure(cfg));
  s = drive_to(d, State::kArmed);
  s.time_us = 1000 * kSecond;
  EXPECT_FALSE(d.update(s).has_value());
}

TEST(Commander, LandedMustPersistForAutoDisarm) {
  Commander c;
  CommanderStatus s = drive_to(c, State::kLand);
  s.landed = true;
  s.time_us = 20 * kSecond;
  EXPECT_FALSE(c.update(s).has_value());
  s.landed = false;  // bounce
  s.time_us = 20 * kSecond + kSecond / 2;
  EXPECT_FALSE(c.update(s).has_value());
  s.landed = true;
  s.time_us = 21 * kSecond;
  EXPECT_FALSE(c.update(s).has_value());  // the clock restarted at 21 s
  s.time_us = 22 * kSecond;
  expect_event(c.update(s), State::kLand, State::kDisarmed, TransitionReason::kLanded);
}

TEST(Commander, RejectsBadConfigurationAndNamesEverything) {
  Commander c;
  CommanderConfig cfg;
  cfg.takeoff_height_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.configure(cfg));
  cfg = CommanderConfig{};
  cfg.land_descent_speed_mps = 0.0;
  EXPECT_FALSE(c.configure(cfg));
  for (int r = 0; r <= static_cast<int>(RefuseReason::kMpcNotReady); ++r) {
    EXPECT_STRNE(to_string(static_cast<RefuseReason>(r)), "unknown");
  }
  for (int r = 0; r <= static_cast<int>(TransitionReason::kArmedIdleTimeout); ++r) {
    EXPECT_STRNE(to_string(static_cast<TransitionReason>(r)), "unknown");
  }
}
