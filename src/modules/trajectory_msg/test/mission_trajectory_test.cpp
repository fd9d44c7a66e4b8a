// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory_msg/mission_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "apflight/msg/trajectory_reference.hpp"
#include "trajectory_msg/controller_engagement.hpp"
#include "trajectory_msg/trajectory_msg.hpp"

namespace apflight::trajectory_msg {
namespace {

// A 10 s straight line north-east at 2 m/s, id 7.
msg::Trajectory line_message(uint32_t id = 7) {
  trajectory::PolyTrajectory t;
  trajectory::PieceCoeffs c = trajectory::PieceCoeffs::Zero();
  c.row(1) = Eigen::RowVector3d(std::sqrt(2.0), std::sqrt(2.0), 0.0);
  EXPECT_TRUE(t.push_back(10.0, c));
  msg::Trajectory m{};
  EXPECT_TRUE(to_message(t, id, 1, &m));
  return m;
}

msg::CommanderStatus in_mission(uint32_t id, uint64_t start_us) {
  msg::CommanderStatus s{};
  s.nav_state = msg::CommanderStatus::NAV_MISSION;
  s.trajectory_id = id;
  s.mission_start_us = start_us;
  return s;
}

TEST(MissionTrajectory, ActiveOnlyForTheCommandersStartedMission) {
  MissionTrajectory mt;
  EXPECT_TRUE(mt.empty());
  EXPECT_FALSE(mt.active(in_mission(7, 1000)));  // nothing received yet
  ASSERT_TRUE(mt.take(line_message(7)));
  EXPECT_TRUE(mt.active(in_mission(7, 1000)));
  EXPECT_FALSE(mt.active(in_mission(8, 1000)));  // the commander flies another trajectory
  EXPECT_FALSE(mt.active(in_mission(7, 0)));     // not started
  msg::CommanderStatus hold = in_mission(7, 1000);
  hold.nav_state = msg::CommanderStatus::NAV_HOLD;
  EXPECT_FALSE(mt.active(hold));
}

// A replan in flight: trajectory 8 continues 7 from 5 s (vehicle time). It is active while the
// commander still reports 7 and after it adopted 8, on its own clock either way; a trajectory
// that continues another one is not active.
TEST(MissionTrajectory, HandOverIsActiveOnItsOwnClockBeforeAndAfterTheCommanderAdoptsIt) {
  MissionTrajectory mt;
  msg::Trajectory handover = line_message(8);
  handover.start_time_us = 5'000'000;
  handover.continues_trajectory_id = 7;
  ASSERT_TRUE(mt.take(handover));
  const msg::CommanderStatus before = in_mission(7, 2'000'000);
  EXPECT_TRUE(mt.active(before));
  EXPECT_NEAR(mt.mission_time_s(before, 6'000'000), 1.0, 1e-12);
  const msg::CommanderStatus after = in_mission(8, 5'000'000);
  EXPECT_TRUE(mt.active(after));
  EXPECT_NEAR(mt.mission_time_s(after, 6'000'000), 1.0, 1e-12);
  EXPECT_FALSE(mt.active(in_mission(6, 2'000'000)));
  handover.start_time_us = 0;  // not a hand-over: continues_trajectory_id means nothing
  ASSERT_TRUE(mt.take(handover));
  EXPECT_FALSE(mt.active(before));
}

TEST(MissionTrajectory, KeepsThePreviousTrajectoryOnABadMessage) {
  MissionTrajectory mt;
  ASSERT_TRUE(mt.take(line_message(7)));
  msg::Trajectory bad = line_message(9);
  bad.coefficients[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(mt.take(bad));
  EXPECT_TRUE(mt.active(in_mission(7, 1000)));
  EXPECT_FALSE(mt.active(in_mission(9, 1000)));
  EXPECT_NEAR(mt.trajectory().total_duration_s(), 10.0, 1e-12);
}

TEST(MissionTrajectory, ClockHeadingAndPhases) {
  const msg::CommanderStatus s = in_mission(7, 2'000'000);
  MissionTrajectory mt;
  EXPECT_NEAR(mt.mission_time_s(s, 3'500'000), 1.5, 1e-12);
  EXPECT_NEAR(mt.mission_time_s(s, 1'000'000), -1.0, 1e-12);  // before the start
  double heading = 123.0;
  EXPECT_FALSE(mt.departure_heading_rad(&heading));
  EXPECT_EQ(heading, 123.0);
  ASSERT_TRUE(mt.take(line_message()));
  ASSERT_TRUE(mt.departure_heading_rad(&heading));
  EXPECT_NEAR(heading, M_PI / 4, 1e-12);
  EXPECT_EQ(mt.phase_at(-1.0), msg::TrajectoryReference::PHASE_HOVER);
  EXPECT_EQ(mt.phase_at(5.0),
            static_cast<uint8_t>(trajectory::flight_phase_at(mt.phases(), 10.0, 5.0)));
}

TEST(MissionTrajectory, HoldPointIsTheCommandersInHold) {
  msg::CommanderStatus s{};
  s.nav_state = msg::CommanderStatus::NAV_HOLD;
  s.hold_position_m[0] = 1.0;
  s.hold_position_m[1] = 2.0;
  s.hold_position_m[2] = -3.0;
  const Eigen::Vector3d here(5.0, 5.0, -1.0);
  EXPECT_EQ(hold_point_m(s, here), Eigen::Vector3d(1.0, 2.0, -3.0));
  s.nav_state = msg::CommanderStatus::NAV_TAKEOFF;
  EXPECT_EQ(hold_point_m(s, here), here);
}

TEST(ControllerEngagement, StatesAndFreshValidEstimates) {
  msg::CommanderStatus st{};
  for (const uint8_t n : {msg::CommanderStatus::NAV_TAKEOFF, msg::CommanderStatus::NAV_HOLD,
                          msg::CommanderStatus::NAV_MISSION, msg::CommanderStatus::NAV_LAND}) {
    st.nav_state = n;
    EXPECT_TRUE(controller_engaged(st)) << int(n);
  }
  for (const uint8_t n : {msg::CommanderStatus::NAV_DISARMED, msg::CommanderStatus::NAV_ARMED}) {
    st.nav_state = n;
    EXPECT_FALSE(controller_engaged(st)) << int(n);
  }
  msg::VehicleState s{};
  s.timestamp = 1'000'000;
  s.attitude_valid = s.velocity_valid = s.position_valid = true;
  EXPECT_TRUE(state_usable(s, 1'000'000 + kStateMaxAgeUs - 1));
  EXPECT_FALSE(state_usable(s, 1'000'000 + kStateMaxAgeUs));
  // a sample stamped after now (clock skew between queues) is fresh, not 2^64 us old
  EXPECT_TRUE(state_usable(s, 999'000));
  s.position_valid = false;
  EXPECT_FALSE(state_usable(s, 1'000'000));
}

}  // namespace
}  // namespace apflight::trajectory_msg
