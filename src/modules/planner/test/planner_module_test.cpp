// SPDX-License-Identifier: BSD-3-Clause
// The planner module on the bus, in lockstep: what it answers (mission_ack) and publishes
// (trajectory) for requests in a mission, in hold and on the ground. The planning itself is
// tested in src/lib/mission_planner.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "trajectory_msg/mission_text.hpp"
#include "trajectory_msg/trajectory_msg.hpp"
#include "work_queue/work_queue.hpp"

apflight::module::Module* apflight_module_factory_planner();

using namespace apflight;
using msg::CommanderStatus;
using msg::MissionAck;
using msg::MissionRequest;

namespace {

constexpr uint64_t kMissionStartUs = 20'000'000;

// A 60 m line north at 10 m/s, 10 m up: 6 s, one piece, trajectory id 1.
msg::Trajectory line_message() {
  trajectory::PolyTrajectory t;
  trajectory::PieceCoeffs c = trajectory::PieceCoeffs::Zero();
  c(0, 2) = -10.0;
  c(1, 0) = 10.0;
  EXPECT_TRUE(t.push_back(6.0, c));
  msg::Trajectory m{};
  EXPECT_TRUE(trajectory_msg::to_message(t, 1, 1, &m));
  return m;
}

class PlannerModule : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    time::enable_lockstep(kMissionStartUs);
    // The largest plan-time budget: the tests' machine (sanitizers, qemu) is not what they check.
    ASSERT_EQ(param::set(param::Id::PLN_MAX_MS, 5000.0), param::SetResult::kOk);
    module::StartContext ctx;
    ctx.lockstep = true;
    ASSERT_TRUE(apflight_module_factory_planner()->start(ctx));
  }

  void publish_status(uint8_t nav_state) {
    CommanderStatus s{};
    s.timestamp = time::now_us();
    s.nav_state = nav_state;
    s.armed = nav_state != CommanderStatus::NAV_DISARMED;
    s.trajectory_id = 1;
    s.mission_start_us = kMissionStartUs;
    s.hold_position_m[2] = -10.0;
    status_pub_.publish(s);
  }
  // Publishes the request, lets the module run; the answer to `sequence`.
  MissionAck request(uint8_t kind, const std::string& yaml, uint32_t sequence) {
    MissionRequest r{};
    r.timestamp = time::now_us();
    r.kind = kind;
    r.sequence = sequence;
    r.target_ned_m[0] = 40.0;
    r.target_ned_m[2] = -12.0;
    EXPECT_TRUE(trajectory_msg::set_mission_text(yaml, &r));
    request_pub_.publish(r);
    advance(10000);
    MissionAck a{};
    MissionAck got{};
    while (ack_sub_.update(&a)) {
      if (a.sequence == sequence) got = a;
    }
    EXPECT_EQ(got.sequence, sequence) << "no answer";
    return got;
  }
  void advance(uint64_t dt_us) {
    wq::WorkQueueManager::instance().advance_to(time::now_us() + dt_us);
  }

  bus::Publication<CommanderStatus> status_pub_{0};
  bus::Publication<msg::Trajectory> trajectory_pub_{0};
  bus::Publication<MissionRequest> request_pub_{0};
  bus::Subscription<MissionAck> ack_sub_{0};
  bus::Subscription<msg::Trajectory> trajectory_sub_{0};
};

const char* kLine =
    "name: t\nstart_ned_m: [0, 0, -10]\nspeed_mps: 10\npath: {type: line, length_m: 80}\n";

}  // namespace

// In a mission 2 s into the line: a new mission is planned from the line's state 0.5 s ahead
// (PLN_LEAD_S) and published as a hand-over from now; a text that is no scenario is refused
// with the reason and nothing is published.
TEST_F(PlannerModule, InAMissionReplansAsAHandOverOrRefuses) {
  advance(2'000'000);
  trajectory_pub_.publish(line_message());
  publish_status(CommanderStatus::NAV_MISSION);
  msg::Trajectory t{};
  while (trajectory_sub_.update(&t)) {
  }
  const uint64_t asked_us = time::now_us();
  MissionAck a = request(MissionRequest::KIND_MISSION, kLine, 1);
  ASSERT_EQ(a.result, MissionAck::RESULT_ACCEPTED) << a.reason_text;
  EXPECT_EQ(a.handover_us, asked_us + 500000);
  EXPECT_EQ(a.trajectory_id, 2u);
  EXPECT_GT(a.plan_ms, 0.0);
  ASSERT_TRUE(trajectory_sub_.update(&t));
  EXPECT_EQ(t.trajectory_id, 2u);
  EXPECT_EQ(t.continues_trajectory_id, 1u);
  EXPECT_EQ(t.start_time_us, asked_us);
  trajectory::PolyTrajectory handover;
  ASSERT_EQ(trajectory_msg::from_message(t, &handover), trajectory::TrajectoryError::kNone);
  // The old line up to the hand-over (2 s in, at 10 m/s north).
  EXPECT_NEAR(handover.position(0.0).x(), 20.0, 1e-9);
  EXPECT_NEAR(handover.position(0.5).x(), 25.0, 1e-9);
  EXPECT_NEAR(handover.velocity(0.5).x(), 10.0, 1e-6);

  a = request(MissionRequest::KIND_MISSION, "path: {type: spiral}", 2);
  EXPECT_EQ(a.result, MissionAck::RESULT_REFUSED);
  EXPECT_NE(std::strstr(a.reason_text, "scenario"), nullptr) << a.reason_text;
  EXPECT_EQ(a.trajectory_id, 0u);
  EXPECT_FALSE(trajectory_sub_.update(&t));
}

// In hold a goto is planned from rest and loaded (no hand-over); before take-off it is refused.
TEST_F(PlannerModule, GotoIsPlannedInHoldAndRefusedOnTheGround) {
  publish_status(CommanderStatus::NAV_HOLD);
  msg::Trajectory t{};
  while (trajectory_sub_.update(&t)) {
  }
  MissionAck a = request(MissionRequest::KIND_GOTO, "", 3);
  ASSERT_EQ(a.result, MissionAck::RESULT_ACCEPTED) << a.reason_text;
  EXPECT_EQ(a.handover_us, 0u);
  ASSERT_TRUE(trajectory_sub_.update(&t));
  EXPECT_EQ(t.start_time_us, 0u);
  EXPECT_EQ(t.continues_trajectory_id, 0u);
  EXPECT_NEAR(t.start_position_m[2], -10.0, 1e-9);

  publish_status(CommanderStatus::NAV_ARMED);
  a = request(MissionRequest::KIND_GOTO, "", 4);
  EXPECT_EQ(a.result, MissionAck::RESULT_REFUSED);
  EXPECT_NE(std::strstr(a.reason_text, "hold"), nullptr) << a.reason_text;
  EXPECT_FALSE(trajectory_sub_.update(&t));
}
