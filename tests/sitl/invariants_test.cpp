// SPDX-License-Identifier: BSD-3-Clause
// The SITL invariant monitor flags what it promises to flag (so a clean metrics.json means
// something): a non-finite field on any topic, a motor demand out of range, an invalid DShot
// frame, and an IMU sample the 400 Hz loop did not answer while armed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "apflight/msg/topics.hpp"
#include "apflight_sitl/invariants.hpp"
#include "bus/topic.hpp"
#include "dshot/dshot_frame.hpp"

using apflight::sitl_app::InvariantMonitor;
namespace msg = apflight::msg;

namespace {

bool mentions(const InvariantMonitor& m, const std::string& needle) {
  const nlohmann::json j = m.to_json();  // keep it alive while iterating
  for (const auto& v : j["first_violations"]) {
    if (v.get<std::string>().find(needle) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST(SitlInvariants, CleanTrafficPassesAndEachViolationIsCaught) {
  apflight::bus::Publication<msg::SensorBaro> baro{0};
  apflight::bus::Publication<msg::MotorThrust> motors{0};
  apflight::bus::Publication<msg::DshotFrames> dshot{0};
  apflight::bus::Publication<msg::SensorImu> imu{0};
  apflight::bus::Publication<msg::CommanderStatus> status{0};
  InvariantMonitor mon(12.0);

  msg::CommanderStatus st{};
  st.armed = true;
  status.publish(st);
  msg::SensorBaro b{};
  b.altitude_m = 10.0f;
  baro.publish(b);
  msg::SensorImu s{};
  imu.publish(s);
  msg::MotorThrust am{};
  for (float& f : am.thrust_n) f = 3.0f;
  motors.publish(am);
  msg::DshotFrames df{};
  for (auto& f : df.frame) f = apflight::dshot::encode_frame(1000, false);
  dshot.publish(df);
  mon.step(1000);
  EXPECT_TRUE(mon.ok()) << mon.to_json().dump();
  EXPECT_GE(mon.to_json()["messages_checked"].get<long>(), 5);

  b.altitude_m = std::numeric_limits<float>::quiet_NaN();  // non-finite field
  baro.publish(b);
  imu.publish(s);  // armed IMU sample without motor_thrust
  mon.step(2000);
  EXPECT_FALSE(mon.ok());
  EXPECT_TRUE(mentions(mon, "non-finite sensor_baro.altitude_m"));
  EXPECT_TRUE(mentions(mon, "IMU sample without motor_thrust"));

  am.thrust_n[2] = 12.5f;  // above the motor maximum
  motors.publish(am);
  df.frame[1] = static_cast<uint16_t>(df.frame[1] ^ 0x1);  // CRC broken
  dshot.publish(df);
  mon.step(3000);
  EXPECT_TRUE(mentions(mon, "thrust 12.5"));
  EXPECT_TRUE(mentions(mon, "invalid DShot frame"));
  const auto j = mon.to_json();
  EXPECT_EQ(j["non_finite"].get<long>(), 1);
  EXPECT_EQ(j["motor_out_of_range"].get<long>(), 1);
  EXPECT_EQ(j["dshot_invalid"].get<long>(), 1);
  EXPECT_EQ(j["rate_loop_misses"].get<long>(), 1);
  EXPECT_EQ(j["messages_lapped"].get<long>(), 0);
}
