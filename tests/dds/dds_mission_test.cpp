// SPDX-License-Identifier: BSD-3-Clause
// Onboard planning over the offboard link: a SITL vehicle process (apflight-sitl --offboard,
// the real dds_bridge and planner module) and this test as the ground station, real Cyclone
// DDS over loopback only. A mission is uploaded as scenario text and planned on the vehicle,
// a goto replans it in flight, and bad requests are refused with the reason while the flight
// in progress continues. Every wait is bounded in wall time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "apflight_gcs/gcs_link.hpp"
#include "tests/support/offboard_vehicle.hpp"

using apflight::gcs::GcsLink;
using apflight::msg::CommanderStatus;
using apflight::msg::DdsBridgeStatus;
using apflight::msg::MissionRequest;
using apflight::msg::VehicleCommand;
using apflight::test_support::poll_until;
using apflight::test_support::VehicleProcess;

namespace {

// A 120 m line north at 10 m/s from the hover point 10 m up.
const char* kLineMission =
    "name: dds_line\nstart_ned_m: [0, 0, -10]\nspeed_mps: 10\n"
    "path: {type: line, length_m: 120, heading_deg: 0}\n";

}  // namespace

TEST(DdsMission, UploadPlanAndReplanInFlightOverDds) {
  VehicleProcess vehicle("dds_mission", 63, "--airframe phi_theory --time-factor 4 --max-time 200");
  ASSERT_TRUE(vehicle.started());
  setenv("CYCLONEDDS_URI", apflight::test_support::loopback_dds_uri().c_str(), 1);
  GcsLink link;
  std::string err, text;
  ASSERT_TRUE(link.open(63, "", 20.0, &err)) << err << vehicle.log();
  ASSERT_TRUE(link.wait_command_matched(20.0));
  ASSERT_TRUE(poll_until(link, 20.0, [&] { return link.state.position_valid; }));
  const double none[3] = {0.0, 0.0, 0.0};

  // On the ground: a text that is no scenario is refused by the planner, with the reason.
  uint32_t seq = link.send_mission_request(MissionRequest::KIND_MISSION, "path: [1, 2", none);
  EXPECT_FALSE(link.wait_answer(seq, 10.0, &text));
  EXPECT_NE(text.find("scenario"), std::string::npos) << text;
  // ... and a malformed request never reaches it: the bridge refuses a NaN goto target.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double bad_target[3] = {nan, 0.0, -10.0};
  seq = link.send_mission_request(MissionRequest::KIND_GOTO, "", bad_target);
  EXPECT_FALSE(link.wait_answer(seq, 10.0, &text));
  EXPECT_NE(text.find("bridge:"), std::string::npos) << text;
  EXPECT_EQ(link.bridge.last_rejected_topic, DdsBridgeStatus::TOPIC_MISSION_REQUEST);

  ASSERT_TRUE(link.wait_answer(link.send_command(VehicleCommand::CMD_ARM), 10.0, &text)) << text;
  ASSERT_TRUE(link.wait_answer(link.send_command(VehicleCommand::CMD_TAKEOFF, 10.0), 10.0, &text))
      << text;
  ASSERT_TRUE(
      poll_until(link, 40.0, [&] { return link.status.nav_state == CommanderStatus::NAV_HOLD; }));
  // In hold: the mission is planned onboard and loaded, then started.
  seq = link.send_mission_request(MissionRequest::KIND_MISSION, kLineMission, none);
  ASSERT_TRUE(link.wait_answer(seq, 10.0, &text)) << text << vehicle.log();
  ASSERT_TRUE(poll_until(link, 10.0, [&] { return link.status.trajectory_loaded; }));
  ASSERT_TRUE(link.wait_answer(link.send_command(VehicleCommand::CMD_MISSION_START), 10.0, &text))
      << text;
  ASSERT_TRUE(poll_until(link, 10.0,
                         [&] { return link.status.nav_state == CommanderStatus::NAV_MISSION; }));
  const uint32_t first_id = link.status.trajectory_id;
  // 3 s into the mission (vehicle time), at speed: a bad mission is refused and the flight
  // in progress goes on with the same trajectory.
  const uint64_t t_start = link.status.mission_start_us;
  ASSERT_TRUE(poll_until(link, 20.0, [&] { return link.state.timestamp > t_start + 3000000; }));
  seq = link.send_mission_request(MissionRequest::KIND_MISSION, "name: x\npath: {type: spiral}\n",
                                  none);
  EXPECT_FALSE(link.wait_answer(seq, 10.0, &text));
  EXPECT_NE(text.find("scenario"), std::string::npos) << text;
  link.poll();
  EXPECT_EQ(link.status.nav_state, CommanderStatus::NAV_MISSION);
  EXPECT_EQ(link.status.trajectory_id, first_id);
  // goto: replanned in flight from the active reference; the commander takes the new
  // trajectory over and the mission goes on to the goto point.
  const double p[4] = {60.0, 30.0, -15.0, 0.0};
  seq = link.send_command_params(VehicleCommand::CMD_GOTO, p);
  ASSERT_TRUE(link.wait_answer(seq, 10.0, &text)) << text << vehicle.log();
  EXPECT_NE(text.find("takes over in flight"), std::string::npos) << text;
  ASSERT_TRUE(poll_until(link, 10.0, [&] { return link.status.trajectory_id != first_id; }));
  EXPECT_EQ(link.status.nav_state, CommanderStatus::NAV_MISSION);
  // The flight ends at the goto point in hold.
  ASSERT_TRUE(poll_until(link, 60.0, [&] { return link.status.mission_complete; }))
      << vehicle.log();
  const double dn = link.state.position_m[0] - p[0], de = link.state.position_m[1] - p[1],
               dd = link.state.position_m[2] - p[2];
  EXPECT_LT(std::sqrt(dn * dn + de * de + dd * dd), 1.0);
  EXPECT_TRUE(link.wait_answer(link.send_command(VehicleCommand::CMD_LAND), 10.0, &text)) << text;
  EXPECT_TRUE(poll_until(link, 60.0, [&] { return !link.status.armed; })) << vehicle.log();
}
