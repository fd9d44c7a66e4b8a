// SPDX-License-Identifier: BSD-3-Clause
// The MAVLink link over a serial device, as a telemetry radio gives it: a SITL vehicle process
// (apflight-sitl --offboard --mavlink-serial) on the slave side of a pseudo-terminal pair, the
// test as the ground station on the master side with the project's frame parser. Every wait is
// bounded in wall time.
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <functional>
#include <memory>
#include <string>

#include "apflight/mavlink/messages.hpp"
#include "mavlink/frame.hpp"
#include "mavlink/mav_enums.hpp"
#include "mavlink/parser.hpp"
#include "tests/support/pty_pair.hpp"
#include "tests/support/offboard_vehicle.hpp"

namespace mav = apflight::mavlink;
using apflight::test_support::VehicleProcess;

namespace {

class GroundSide {
 public:
  bool ok() const { return pty_.ok(); }
  const std::string& device() const { return pty_.slave(); }

  template <class Message>
  bool send(const Message& m) {
    uint8_t frame[mav::kMaxFrameBytes];
    const std::size_t n = mav::encode_message(m, sender_, nullptr, frame);
    return send_bytes(frame, n);
  }
  bool send_bytes(const uint8_t* data, std::size_t n) {
    return ::write(pty_.master(), data, n) == static_cast<ssize_t>(n);
  }

  // Reads frames until on_frame returns true or timeout_s; false at the timeout.
  bool until(double timeout_s, const std::function<bool(const mav::Frame&)>& on_frame) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{pty_.master(), POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      uint8_t buf[512];
      const ssize_t n = ::read(pty_.master(), buf, sizeof(buf));
      for (ssize_t i = 0; i < n; ++i) {
        if (parser_.push(buf[i]) && on_frame(parser_.frame())) return true;
      }
    }
    return false;
  }
  const mav::ParserStats& stats() const { return parser_.stats(); }

 private:
  apflight::test_support::PtyPair pty_;
  mav::Parser parser_;
  mav::Sender sender_{255, 190, 0};  // a ground station (QGroundControl's ids)
};

// A vehicle on the ground side's device at that baud rate; its first HEARTBEAT in *hb.
::testing::AssertionResult start_vehicle(GroundSide& ground, int baud, int domain,
                                         std::unique_ptr<VehicleProcess>* vehicle,
                                         mav::Heartbeat* hb) {
  if (!ground.ok()) return ::testing::AssertionFailure() << "no pseudo-terminal";
  // Its own UDP port, so that other MAVLink tests on this machine do not share it.
  *vehicle = std::make_unique<VehicleProcess>(
      "mavlink_serial_" + std::to_string(baud), domain,
      "--airframe phi_theory --time-factor 1 --max-time 120 --mavlink-serial " + ground.device() +
          " --param MAV_SER_BAUD=" + std::to_string(baud) + " --param MAV_UDP_PORT=18641");
  if (!(*vehicle)->started()) return ::testing::AssertionFailure() << "no vehicle process";
  if (!ground.until(30.0, [&](const mav::Frame& f) { return f.decode_as(hb); }))
    return ::testing::AssertionFailure() << "no HEARTBEAT\n" << (*vehicle)->log();
  return ::testing::AssertionSuccess();
}

}  // namespace

// Telemetry, a parameter read and a command answered over the serial link; noise on the line
// is skipped and the link carries on.
TEST(MavlinkSerial, TelemetryParametersAndCommandsOverAPty) {
  GroundSide ground;
  std::unique_ptr<VehicleProcess> process;
  mav::Heartbeat hb;
  ASSERT_TRUE(start_vehicle(ground, 57600, 66, &process, &hb));
  const VehicleProcess& vehicle = *process;
  EXPECT_EQ(hb.type, mav::kMavTypeVtolTailsitterQuadrotor);
  int attitude = 0, position = 0, gps = 0, hud = 0, sys = 0;
  ground.until(3.0, [&](const mav::Frame& f) {
    attitude += f.message_id == mav::Attitude::kId;
    position += f.message_id == mav::LocalPositionNed::kId;
    gps += f.message_id == mav::GpsRawInt::kId;
    hud += f.message_id == mav::VfrHud::kId;
    sys += f.message_id == mav::SysStatus::kId;
    return false;
  });
  EXPECT_GT(attitude, 0);
  EXPECT_GT(position, 0);
  EXPECT_GT(gps, 0);
  EXPECT_GT(hud, 0);
  EXPECT_GT(sys, 0);
  // Line noise first (no start byte in it): skipped, the next frame is read.
  const uint8_t noise[] = {0x00, 0x05, 0x13, 0x11, 0xFF, 0x55, 0x42, 0x0D, 0x0A};
  ASSERT_TRUE(ground.send_bytes(noise, sizeof(noise)));
  mav::ParamRequestRead read;
  read.target_system = 1;
  read.target_component = 1;
  read.param_index = -1;
  std::strncpy(read.param_id, "MAV_SER_BAUD", sizeof(read.param_id));
  ASSERT_TRUE(ground.send(read));
  mav::ParamValue value;
  ASSERT_TRUE(ground.until(10.0, [&](const mav::Frame& f) {
    return f.decode_as(&value) && std::strncmp(value.param_id, "MAV_SER_BAUD", 16) == 0;
  })) << vehicle.log();
  // An int32 parameter travels bytewise in the float field (MAV_PARAM_TYPE_INT32).
  int32_t baud = 0;
  std::memcpy(&baud, &value.param_value, sizeof(baud));
  EXPECT_EQ(value.param_type, 6);
  EXPECT_EQ(baud, 57600);
  mav::CommandLong unknown;
  unknown.target_system = 1;
  unknown.target_component = 1;
  unknown.command = 31999;
  ASSERT_TRUE(ground.send(unknown));
  mav::CommandAck ack;
  ASSERT_TRUE(ground.until(10.0, [&](const mav::Frame& f) {
    return f.decode_as(&ack) && ack.command == 31999;
  })) << vehicle.log();
  EXPECT_EQ(ack.result, mav::kResultUnsupported);
  EXPECT_EQ(ack.target_system, 255);
  EXPECT_EQ(ground.stats().bad_checksum, 0u);  // nothing the vehicle sent was damaged
  EXPECT_NE(vehicle.log().find("telemetry 3671 of 5760 bytes/s (64 %)"), std::string::npos)
      << vehicle.log();
}

// A baud rate below what the configured streams need is said at start-up, with the figures.
TEST(MavlinkSerial, ALinkBudgetOverTheBaudRateIsWarnedAtStartUp) {
  GroundSide ground;
  std::unique_ptr<VehicleProcess> vehicle;
  mav::Heartbeat hb;
  ASSERT_TRUE(start_vehicle(ground, 9600, 67, &vehicle, &hb));
  EXPECT_NE(vehicle->log().find("WARNING: serial " + ground.device() +
                                " at 9600 baud carries 960 bytes/s, the telemetry streams need "
                                "3671 (382 %)"),
            std::string::npos)
      << vehicle->log();
}

// A device that is not there is a bad command line (exit 2), not a vehicle without a link.
TEST(MavlinkSerial, AMissingDeviceIsBadInput) {
  VehicleProcess vehicle("mavlink_serial_missing", 68,
                         "--mavlink-serial /nonexistent/ttyRADIO --max-time 5");
  ASSERT_TRUE(vehicle.started());
  EXPECT_EQ(vehicle.wait(30.0), 2) << vehicle.log();
  EXPECT_NE(vehicle.log().find("/nonexistent/ttyRADIO"), std::string::npos) << vehicle.log();
}
