// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <cmath>

#include "mavlink/commands.hpp"
#include "mavlink/mav_enums.hpp"

using namespace apflight::mavlink;

TEST(MavlinkCommands, ArmDisarmAndTheKillSwitch) {
  CommandLong c;
  c.command = kCmdComponentArmDisarm;
  c.param1 = 1;
  const Home home{47, 8, 400};
  Translation t = translate(c, home);
  ASSERT_TRUE(t.ok);
  EXPECT_EQ(t.action, Action::kArm);
  c.param1 = 0;
  t = translate(c, home);
  EXPECT_EQ(t.action, Action::kDisarm);
  EXPECT_FALSE(t.force);
  c.param2 = kForceDisarmMagic;
  EXPECT_TRUE(translate(c, home).force);
  c.param1 = 0.5F;
  t = translate(c, home);
  EXPECT_FALSE(t.ok);
  EXPECT_EQ(t.result, kResultDenied);
}

TEST(MavlinkCommands, TakeoffAltitudeAboveSeaLevelOrHome) {
  const Home home{47, 8, 400};
  CommandLong c;
  c.command = kCmdNavTakeoff;
  c.param7 = NAN;  // QGroundControl's "default"
  EXPECT_DOUBLE_EQ(translate(c, home).takeoff_height_m, 0.0);
  c.param7 = 410;  // AMSL in COMMAND_LONG
  EXPECT_DOUBLE_EQ(translate(c, home).takeoff_height_m, 10.0);
  c.param7 = 300;  // below home
  EXPECT_FALSE(translate(c, home).ok);
  CommandInt i;
  i.command = kCmdNavTakeoff;
  i.frame = 3;  // GLOBAL_RELATIVE_ALT
  i.z = 7;
  const Translation t = translate(i, home);
  ASSERT_TRUE(t.ok);
  EXPECT_DOUBLE_EQ(t.takeoff_height_m, 7.0);
}

TEST(MavlinkCommands, ModesAndUnsupportedCommands) {
  const Home home;
  CommandLong c;
  c.command = kCmdDoSetMode;
  c.param1 = kModeFlagCustomModeEnabled;
  c.param2 = static_cast<float>(apflight::commander::State::kHold);
  EXPECT_EQ(translate(c, home).action, Action::kHold);
  c.param2 = static_cast<float>(apflight::commander::State::kArmed);
  EXPECT_FALSE(translate(c, home).ok);
  c.command = kCmdNavLand;
  EXPECT_EQ(translate(c, home).action, Action::kLand);
  c.command = kCmdNavReturnToLaunch;
  EXPECT_EQ(translate(c, home).action, Action::kReturn);
  c.command = 31000;
  EXPECT_EQ(translate(c, home).result, kResultUnsupported);
}

TEST(MavlinkCommands, RepositionIsAGotoAboutHome) {
  const Home home{47.39, 8.54, 400};
  CommandInt i;
  i.command = kCmdDoReposition;
  i.frame = kFrameGlobalRelativeAltInt;
  i.x = 473909000;  // 0.0009 deg = 100.08 m north
  i.y = 85400000;
  i.z = 15;
  Translation t = translate(i, home);
  ASSERT_TRUE(t.ok) << t.reason;
  EXPECT_EQ(t.action, Action::kGoto);
  EXPECT_NEAR(t.goto_ned_m.x(), 100.08, 0.01);
  EXPECT_NEAR(t.goto_ned_m.y(), 0.0, 1e-6);
  EXPECT_NEAR(t.goto_ned_m.z(), -15.0, 1e-9);
  i.frame = kFrameGlobalInt;  // above sea level
  i.z = 420;
  EXPECT_NEAR(translate(i, home).goto_ned_m.z(), -20.0, 1e-4);
  i.x = 0;  // QGroundControl's "here": no position
  i.y = 0;
  EXPECT_EQ(translate(i, home).result, kResultDenied);
  i.x = 473909000;
  i.y = 85400000;
  i.z = NAN;
  EXPECT_EQ(translate(i, home).result, kResultDenied);
  CommandLong c;  // degrees in param5/6, altitude above sea level
  c.command = kCmdDoReposition;
  c.param5 = 47.3909F;
  c.param6 = 8.54F;
  c.param7 = 410;
  t = translate(c, home);
  ASSERT_TRUE(t.ok) << t.reason;
  EXPECT_NEAR(t.goto_ned_m.x(), 100.08, 0.5);  // float degrees: ~0.4 m
  EXPECT_NEAR(t.goto_ned_m.z(), -10.0, 1e-4);
}
