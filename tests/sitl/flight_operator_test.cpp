// SPDX-License-Identifier: BSD-3-Clause
// The SITL operator's command handshake, driven over the bus by the test in the commander's
// place: a refusal followed by an acceptance is no failure; refusals until the retries run
// out fail the flight with the vehicle's reason.
#include "apflight_sitl/flight_operator.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "time/clock.hpp"

namespace {

namespace msg = apflight::msg;
using apflight::sitl_app::FlightOperator;
using apflight::sitl_app::OperatorPhase;

apflight::trajectory::PolyTrajectory hover_trajectory() {
  apflight::trajectory::PolyTrajectory t;
  apflight::trajectory::PieceCoeffs c = apflight::trajectory::PieceCoeffs::Zero();
  c.row(0) << 0.0, 0.0, -5.0;
  t.push_back(5.0, c);
  return t;
}

class CommanderStandIn {
 public:
  // Publishes a valid state estimate; returns the newest scripted command the operator sent.
  bool step(uint64_t now_us, msg::VehicleCommand* cmd) {
    msg::VehicleState s{};
    s.timestamp = now_us;
    s.attitude_valid = s.velocity_valid = s.position_valid = true;
    s.q[0] = 1.0;
    state_pub_.publish(s);
    bool got = false;
    msg::VehicleCommand c{};
    while (cmd_sub_.update(&c)) {
      if (c.command == msg::VehicleCommand::CMD_LINK_HEARTBEAT) continue;  // not scripted
      *cmd = c;
      got = true;
    }
    return got;
  }
  void answer(const msg::VehicleCommand& c, bool accept, const char* reason) {
    msg::VehicleCommandAck a{};
    a.timestamp = apflight::time::now_us();
    a.command = c.command;
    a.sequence = c.sequence;
    a.result =
        accept ? msg::VehicleCommandAck::RESULT_ACCEPTED : msg::VehicleCommandAck::RESULT_REFUSED;
    std::strncpy(a.reason_text, reason, sizeof(a.reason_text) - 1);
    ack_pub_.publish(a);
  }

 private:
  apflight::bus::Publication<msg::VehicleState> state_pub_{0};
  apflight::bus::Publication<msg::VehicleCommandAck> ack_pub_{0};
  apflight::bus::Subscription<msg::VehicleCommand> cmd_sub_{0};
};

// Runs the operator until it sends its next command (bounded in simulated time).
bool next_command(FlightOperator& op, CommanderStandIn& cmdr, uint64_t* t_us,
                  msg::VehicleCommand* c) {
  for (int i = 0; i < 20000; ++i) {
    *t_us += 2500;
    apflight::time::set_lockstep_time(*t_us);
    op.step(*t_us);
    if (cmdr.step(*t_us, c)) return true;
  }
  return false;
}

}  // namespace

// An operator on a hover trajectory at lockstep time 0, and the stand-in commander.
class FlightOperatorTest : public ::testing::Test {
 protected:
  // First member: the clock is in lockstep before the operator exists.
  const bool lockstep_ = (apflight::time::enable_lockstep(0), true);
  const apflight::trajectory::PolyTrajectory traj = hover_trajectory();
  FlightOperator op{traj, 5.0};
  CommanderStandIn cmdr;
  uint64_t t = 0;
};

TEST_F(FlightOperatorTest, ARefusalRetriedAndThenAcceptedIsNoFailure) {
  msg::VehicleCommand c{};
  ASSERT_TRUE(next_command(op, cmdr, &t, &c));
  ASSERT_EQ(c.command, msg::VehicleCommand::CMD_ARM);
  cmdr.answer(c, false, "state estimate invalid");
  msg::VehicleCommand retry{};
  ASSERT_TRUE(next_command(op, cmdr, &t, &retry));  // the retry, after the back-off
  EXPECT_EQ(retry.command, msg::VehicleCommand::CMD_ARM);
  EXPECT_NE(retry.sequence, c.sequence);
  cmdr.answer(retry, true, "accepted");
  msg::VehicleCommand takeoff{};
  ASSERT_TRUE(next_command(op, cmdr, &t, &takeoff));
  EXPECT_EQ(takeoff.command, msg::VehicleCommand::CMD_TAKEOFF);
  EXPECT_EQ(op.phase(), OperatorPhase::kTakeoff);
  EXPECT_TRUE(op.failure().empty()) << op.failure();
}

TEST_F(FlightOperatorTest, RefusalsUntilTheRetriesRunOutFailWithTheReason) {
  msg::VehicleCommand c{};
  int refused = 0;
  while (op.phase() != OperatorPhase::kFailed && next_command(op, cmdr, &t, &c)) {
    ASSERT_EQ(c.command, msg::VehicleCommand::CMD_ARM);
    cmdr.answer(c, false, "preflight check failed");
    ASSERT_LT(++refused, 50);
  }
  // One more step lets the operator see the last refusal run out.
  for (int i = 0; i < 2000 && op.phase() != OperatorPhase::kFailed; ++i) {
    t += 2500;
    apflight::time::set_lockstep_time(t);
    op.step(t);
  }
  EXPECT_EQ(op.phase(), OperatorPhase::kFailed);
  EXPECT_NE(op.failure().find("refused: preflight check failed"), std::string::npos)
      << op.failure();
  EXPECT_GT(refused, 5);
}
