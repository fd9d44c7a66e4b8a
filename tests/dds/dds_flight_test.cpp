// The offboard link end to end: a SITL vehicle process (apflight-sitl --offboard, the real
// dds_bridge) and ground processes talking real Cyclone DDS over loopback only
// (config/dds/cyclonedds_loopback.xml). Every wait is bounded in vehicle or wall time.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "apflight_gcs/gcs_link.hpp"
#include "offboard_validation/offboard_validation.hpp"
#include "tests/support/offboard_vehicle.hpp"
#include "tests/support/run_command.hpp"

extern char** environ;

namespace fs = std::filesystem;
using apflight::gcs::GcsLink;
using apflight::gcs::monotonic_us;
using apflight::msg::CommanderStatus;
using apflight::msg::DdsBridgeStatus;
using apflight::msg::VehicleCommand;
using apflight::test_support::poll_until;
using apflight::test_support::VehicleProcess;
namespace ov = apflight::offboard_validation;

namespace {

std::string dds_env() {
  return apflight::test_support::loopback_dds_env();
}

}  // namespace

// apflight-gcs plans on the ground and flies arm, take-off, upload, mission, land over DDS;
// vehicle_state arrives at the configured 50 Hz with no gap.
TEST(DdsFlight, GcsPlansAndFliesTheVehicleOverDds) {
  VehicleProcess vehicle("dds_flight", 61, "--airframe phi_theory --time-factor 4 --max-time 200");
  ASSERT_TRUE(vehicle.started());
  const std::string summary_path = vehicle.out() + "/gcs_summary.json";
  std::string out;
  const int rc = apflight::test_support::run_command(
      dds_env() +
          "bin/apflight-gcs --domain 61 --timeout 20 plan-and-fly --scenario circle "
          "--speed 10 --max-wall 150 --summary " +
          summary_path,
      &out);
  const int vehicle_rc = vehicle.wait(30.0);
  ASSERT_EQ(rc, 0) << out << vehicle.log();
  std::ifstream f(summary_path);
  const nlohmann::json s = nlohmann::json::parse(f, nullptr, false);
  ASSERT_TRUE(s.is_object()) << out;
  EXPECT_TRUE(s["ok"].get<bool>()) << out;
  EXPECT_TRUE(s["mission_complete"].get<bool>()) << out;
  // Telemetry: best-effort at 50 Hz on loopback, nothing missing.
  // On a gap, the bridge's counters say where it was lost: tap_overflows on the vehicle,
  // otherwise between the writer and this process.
  const auto& vs = s["vehicle_state"];
  EXPECT_EQ(vs["gaps"].get<int>(), 0) << vs.dump() << " bridge " << s["bridge"].dump();
  EXPECT_NEAR(vs["rate_hz"].get<double>(), 50.0, 0.5) << vs.dump();
  EXPECT_LE(vs["max_gap_ms"].get<double>(), 30.0) << vs.dump();
  EXPECT_GT(vs["samples"].get<int>(), 1500) << vs.dump();
  // The mission flown as planned, seen from the ground.
  EXPECT_GT(s["tracking"]["samples"].get<int>(), 500);
  EXPECT_LT(s["tracking"]["rmse_m"].get<double>(), 0.35) << out;
  EXPECT_EQ(s["bridge"]["rejected_in"].get<int>(), 0);
  EXPECT_EQ(s["bridge"]["write_failures"].get<int>(), 0);
  // The vehicle process saw a flight and a landing, no crash.
  EXPECT_EQ(vehicle_rc, 0) << vehicle.log();
  const nlohmann::json m = vehicle.metrics();
  ASSERT_TRUE(m.is_object()) << vehicle.log();
  EXPECT_FALSE(m["crashed"].get<bool>());
  EXPECT_TRUE(m["flown"].get<bool>());
  EXPECT_EQ(m["stop_reason"].get<std::string>(), "landed and disarmed");
}

namespace {

// A two-piece trajectory that hovers at p for 2 x 5 s.
apflight::msg::Trajectory hover_at(const double p[3], uint32_t id) {
  apflight::msg::Trajectory t{};
  t.trajectory_id = id;
  t.piece_count = 2;
  for (int i = 0; i < 2; ++i) {
    t.duration_s[i] = 5.0;
    for (int a = 0; a < 3; ++a) t.coefficients[(i * 8) * 3 + a] = p[a];
  }
  for (int a = 0; a < 3; ++a) t.start_position_m[a] = p[a];
  return t;
}

}  // namespace

// Garbage from the ground never reaches the bus: each malformed sample is dropped, counted
// under its reason and reported on dds_bridge_status, while the vehicle keeps hovering.
TEST(DdsFlight, MalformedInboundSamplesAreRejectedAndTheVehicleKeepsFlying) {
  VehicleProcess vehicle("dds_malformed", 62,
                         "--airframe phi_theory --time-factor 4 --max-time 200");
  ASSERT_TRUE(vehicle.started());
  setenv("CYCLONEDDS_URI", apflight::test_support::loopback_dds_uri().c_str(), 1);
  GcsLink link;
  std::string err;
  ASSERT_TRUE(link.open(62, "", 20.0, &err)) << err << vehicle.log();
  ASSERT_TRUE(poll_until(link, 20.0, [&] { return link.state.position_valid; }));
  std::string text;
  ASSERT_TRUE(link.wait_answer(link.send_command(VehicleCommand::CMD_ARM), 10.0, &text)) << text;
  ASSERT_TRUE(link.wait_answer(link.send_command(VehicleCommand::CMD_TAKEOFF, 4.0), 10.0, &text))
      << text;
  ASSERT_TRUE(
      poll_until(link, 30.0, [&] { return link.status.nav_state == CommanderStatus::NAV_HOLD; }));

  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Commands: unknown code, NaN parameter, out-of-range take-off height.
  struct BadCommand {
    uint16_t code;
    double param0;
    ov::Reason reason;
  };
  for (const BadCommand& c :
       {BadCommand{99, 0.0, ov::Reason::kUnknownCommand},
        BadCommand{VehicleCommand::CMD_TAKEOFF, nan, ov::Reason::kNonFinite},
        BadCommand{VehicleCommand::CMD_LAND, 1e9, ov::Reason::kParamOutOfRange}}) {
    const uint32_t before = link.bridge.rejected_by_reason[static_cast<int>(c.reason)];
    const uint32_t seq = link.send_command(c.code, c.param0);
    EXPECT_FALSE(link.wait_answer(seq, 10.0, &text)) << c.code;
    EXPECT_NE(text.find("bridge:"), std::string::npos) << text;
    EXPECT_EQ(link.bridge.last_rejected_sequence, seq);
    EXPECT_EQ(link.bridge.rejected_by_reason[static_cast<int>(c.reason)], before + 1) << text;
  }
  // Trajectories: negative duration, 65535 pieces (the most a uint16 piece count can claim;
  // the message holds 64), NaN coefficient, and a start 1 km away.
  double p[3] = {link.state.position_m[0], link.state.position_m[1], link.state.position_m[2]};
  struct BadTrajectory {
    apflight::msg::Trajectory t;
    ov::Reason reason;
  };
  std::vector<BadTrajectory> bad;
  bad.push_back({hover_at(p, 11), ov::Reason::kBadDuration});
  bad.back().t.duration_s[1] = -1.0;
  bad.push_back({hover_at(p, 12), ov::Reason::kBadPieceCount});
  bad.back().t.piece_count = 65535;
  bad.push_back({hover_at(p, 13), ov::Reason::kNonFinite});
  bad.back().t.coefficients[5] = nan;
  const double far[3] = {p[0] + 1000.0, p[1], p[2]};
  bad.push_back({hover_at(far, 14), ov::Reason::kStartFarFromVehicle});
  for (const BadTrajectory& b : bad) {
    const uint32_t before = link.bridge.rejected_by_reason[static_cast<int>(b.reason)];
    ASSERT_TRUE(link.send_trajectory(b.t));
    EXPECT_TRUE(poll_until(
        link, 10.0,
        [&] { return link.bridge.rejected_by_reason[static_cast<int>(b.reason)] == before + 1; }))
        << "reason " << static_cast<int>(b.reason) << ": " << link.bridge.last_reason_text;
    EXPECT_EQ(link.bridge.last_rejected_topic, DdsBridgeStatus::TOPIC_TRAJECTORY);
    EXPECT_EQ(link.bridge.last_reason, static_cast<int>(b.reason));
    EXPECT_STRNE(link.bridge.last_reason_text, "");
    EXPECT_NE(link.active_trajectory.trajectory_id, b.t.trajectory_id);
  }
  EXPECT_EQ(link.bridge.rejected_in, 7u);
  // Still hovering, armed, where it was; and a valid upload is still accepted.
  EXPECT_EQ(link.status.nav_state, CommanderStatus::NAV_HOLD);
  EXPECT_TRUE(link.status.armed);
  EXPECT_LT(std::fabs(link.state.position_m[2] - p[2]), 0.5);
  ASSERT_TRUE(link.send_trajectory(hover_at(p, 15)));
  EXPECT_TRUE(poll_until(link, 10.0, [&] { return link.active_trajectory.trajectory_id == 15u; }));
  EXPECT_TRUE(link.wait_answer(link.send_command(VehicleCommand::CMD_LAND), 10.0, &text)) << text;
  EXPECT_TRUE(poll_until(link, 60.0, [&] { return !link.status.armed; }));
  EXPECT_EQ(vehicle.wait(30.0), 0) << vehicle.log();
  EXPECT_FALSE(vehicle.metrics()["crashed"].get<bool>());
}
