// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mavlink/mav_enums.hpp"
#include "mavlink/mission_progress.hpp"

using namespace apflight::mavlink;

namespace {

const Home kHome{47.39, 8.54, 400.0};

MissionItemInt item(uint16_t command, double north_m, double east_m, float height_m) {
  MissionItemInt it;
  it.command = command;
  it.frame = kFrameGlobalRelativeAltInt;
  if (north_m != 0.0 || east_m != 0.0) {
    it.x = static_cast<int32_t>(std::lround((kHome.latitude_deg + north_m / 111194.93) * 1e7));
    it.y = static_cast<int32_t>(std::lround(
        (kHome.longitude_deg + east_m / (111194.93 * std::cos(kHome.latitude_deg * M_PI / 180))) *
        1e7));
  }
  it.z = height_m;
  return it;
}

}  // namespace

TEST(MissionProgress, PointsAreReachedInOrderWithinTheirAcceptanceRadius) {
  MissionItemInt wp = item(kCmdNavWaypoint, 60, 0, 12);
  wp.param2 = 5;  // acceptance radius
  MissionItemInt speed;
  speed.command = kCmdDoChangeSpeed;
  const MissionItemInt items[] = {item(kCmdNavTakeoff, 0, 0, 10), speed, wp,
                                  item(kCmdNavWaypoint, 60, 50, 12), item(kCmdNavLand, 0, 0, 0)};
  MissionProgress p;
  p.start(items, 5, kHome);
  uint16_t seq = 99;
  EXPECT_EQ(p.current_seq(), 0);
  ASSERT_TRUE(p.update(Eigen::Vector3d(15, 5, -20), &seq));  // NAV_TAKEOFF: where it starts
  EXPECT_EQ(seq, 0);
  EXPECT_EQ(p.current_seq(), 2);  // DO_CHANGE_SPEED has no position
  // The second point is not reached before the first, however close.
  EXPECT_FALSE(p.update(Eigen::Vector3d(60, 50, -12), &seq));
  // The corridor box: +-5 m (param2) and 1 m of tracking margin across, +-0.5 m and 1 m up.
  EXPECT_FALSE(p.update(Eigen::Vector3d(53.9, 0, -12), &seq));
  EXPECT_FALSE(p.update(Eigen::Vector3d(55, 0, -13.6), &seq));
  ASSERT_TRUE(p.update(Eigen::Vector3d(54.1, 5.9, -13.4), &seq));  // a corner, 8.3 m away
  EXPECT_EQ(seq, 2);
  EXPECT_FALSE(p.update(Eigen::Vector3d(60, 46.9, -12), &seq));  // the default +-2 m box, +1 m
  ASSERT_TRUE(p.update(Eigen::Vector3d(57.1, 47.1, -12), &seq));
  EXPECT_EQ(seq, 3);
  // NAV_LAND at the previous point has no point of its own: the mission is complete.
  EXPECT_TRUE(p.complete());
  EXPECT_EQ(p.current_seq(), 5);
  EXPECT_FALSE(p.update(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0), &seq));
  p.stop();
  EXPECT_FALSE(p.active());
}
