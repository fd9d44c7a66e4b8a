// SPDX-License-Identifier: BSD-3-Clause
// The SITL invariant monitor flags what it promises to flag (so a clean metrics.json means
// something): a non-finite field on any topic, a motor demand out of range, an invalid DShot
// frame, and an IMU sample the 400 Hz loop did not answer while armed (in lockstep within the
// physics step, in real-time mode before the next IMU sample).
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
  InvariantMonitor mon(12.0, /*lockstep=*/true);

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

// Real-time mode: the plant steps at twice the IMU rate and the firmware answers on its own
// threads, so an answer may come on the physics step between two IMU samples; it counts for the
// IMU sample before it. A sample that is never answered is a miss; one published back to back
// with the next (the simulator waking late) is not judged.
TEST(SitlInvariants, RealTimeModeJudgesEachImuSampleByTheNextOne) {
  apflight::bus::Publication<msg::MotorThrust> motors{0};
  apflight::bus::Publication<msg::SensorImu> imu{0};
  apflight::bus::Publication<msg::CommanderStatus> status{0};
  InvariantMonitor mon(12.0, /*lockstep=*/false);
  msg::CommanderStatus st{};
  st.armed = true;
  status.publish(st);
  msg::MotorThrust am{};
  for (float& f : am.thrust_n) f = 3.0f;
  msg::SensorImu s{};
  auto imu_at = [&](uint64_t t_us) {
    s.timestamp_sample = t_us;
    imu.publish(s);
  };
  // Sample at 0 answered on the physics step at 1250, sample at 2500 answered likewise.
  uint64_t t = 1000000;
  imu_at(t);
  mon.step(t, t);
  motors.publish(am);
  mon.step(t + 1250, t + 1250);
  imu_at(t + 2500);
  mon.step(t + 2500, t + 2500);
  motors.publish(am);
  mon.step(t + 3750, t + 3750);
  imu_at(t + 5000);
  mon.step(t + 5000, t + 5000);
  EXPECT_TRUE(mon.ok()) << mon.to_json().dump();
  EXPECT_EQ(mon.to_json()["rate_loop_cycles"].get<long>(), 2);
  // The sample at 5000 is never answered: a miss at the next sample.
  mon.step(t + 6250, t + 6250);
  imu_at(t + 7500);
  mon.step(t + 7500, t + 7500);
  EXPECT_FALSE(mon.ok());
  EXPECT_EQ(mon.to_json()["rate_loop_misses"].get<long>(), 1);
  EXPECT_TRUE(mentions(mon, "IMU sample without motor_thrust before the next IMU sample"));
  // The simulator woke 10 ms late: the samples it owes follow each other within microseconds
  // and are not judged.
  imu_at(t + 10000);
  mon.step(t + 10000, t + 17510);
  imu_at(t + 12500);
  mon.step(t + 12500, t + 17520);
  const auto j = mon.to_json();
  EXPECT_EQ(j["rate_loop_misses"].get<long>(), 2);  // the sample at 7500 went unanswered
  EXPECT_EQ(j["sim_late_imu_samples"].get<long>(), 1);
}
