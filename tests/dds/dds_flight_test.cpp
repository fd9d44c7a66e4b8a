// SPDX-License-Identifier: BSD-3-Clause
// The offboard link end to end: a SITL vehicle process (apflight-sitl --offboard, the real
// dds_bridge) and ground processes talking real Cyclone DDS over loopback only
// (config/dds/cyclonedds_loopback.xml). Every wait is bounded in vehicle or wall time.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apflight_gcs/gcs_link.hpp"
#include "apflight_gcs/param_command.hpp"
#include "offboard_validation/offboard_validation.hpp"
#include "param/param.hpp"
#include "tests/support/offboard_vehicle.hpp"
#include "tests/support/run_command.hpp"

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

// Joins the vehicle's domain, arms and takes off to 4 m; success once the vehicle holds.
::testing::AssertionResult take_off_to_hold(GcsLink& link, int domain,
                                            const VehicleProcess& vehicle) {
  setenv("CYCLONEDDS_URI",
         apflight::test_support::loopback_dds_uri().c_str(), 1);
  std::string text;
  if (!link.open(domain, "", 20.0, &text))
    return ::testing::AssertionFailure() << text << vehicle.log();
  if (!link.wait_command_matched(20.0))
    return ::testing::AssertionFailure() << "the vehicle does not take commands";
  if (!poll_until(link, 20.0, [&] { return link.state.position_valid; }))
    return ::testing::AssertionFailure() << "no valid position";
  if (!link.wait_answer(link.send_command(VehicleCommand::CMD_ARM), 10.0, &text))
    return ::testing::AssertionFailure() << "arm: " << text;
  if (!link.wait_answer(link.send_command(VehicleCommand::CMD_TAKEOFF, 4.0), 10.0, &text))
    return ::testing::AssertionFailure() << "takeoff: " << text;
  if (!poll_until(link, 30.0, [&] { return link.status.nav_state == CommanderStatus::NAV_HOLD; }))
    return ::testing::AssertionFailure() << "no hold after the take-off";
  return ::testing::AssertionSuccess();
}

}  // namespace

// Garbage from the ground never reaches the bus: each malformed sample is dropped, counted
// under its reason and reported on dds_bridge_status, while the vehicle keeps hovering.
TEST(DdsFlight, MalformedInboundSamplesAreRejectedAndTheVehicleKeepsFlying) {
  VehicleProcess vehicle("dds_malformed", 62,
                         "--airframe phi_theory --time-factor 4 --max-time 200");
  ASSERT_TRUE(vehicle.started());
  GcsLink link;
  ASSERT_TRUE(take_off_to_hold(link, 62, vehicle));
  std::string text;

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

namespace {

// apflight-gcs against the vehicle of that domain: its exit status and what it printed.
int gcs(int domain, const std::string& args, std::string* out) {
  out->clear();
  return apflight::test_support::run_command(
      dds_env() + "bin/apflight-gcs --domain " + std::to_string(domain) + " --timeout 20 " + args,
      out);
}

}  // namespace

// apflight-gcs param get|set|list on a vehicle on the ground: values with their definition,
// every refusal with its reason and exit status 1, bad input 2, no vehicle 3; a set value is
// the value the vehicle has afterwards.
TEST(DdsFlight, GcsReadsAndSetsParametersAtRunTime) {
  VehicleProcess vehicle("dds_param", 63, "--airframe phi_theory --time-factor 1 --max-time 600");
  ASSERT_TRUE(vehicle.started());
  std::string out;
  ASSERT_EQ(gcs(63, "param get MAV_RATE_ATT", &out), 0) << out << vehicle.log();
  EXPECT_NE(out.find("MAV_RATE_ATT = 20 Hz (float, 0 .. 100, in flight: yes)"), std::string::npos)
      << out;
  EXPECT_EQ(gcs(63, "param get NO_SUCH_PARAM", &out), 1) << out;
  EXPECT_NE(out.find("REFUSED (unknown parameter 'NO_SUCH_PARAM')"), std::string::npos) << out;
  EXPECT_EQ(gcs(63, "param set MAV_RATE_ATT 500", &out), 1) << out;
  EXPECT_NE(out.find("out of range (500, allowed 0 .. 100 Hz)"), std::string::npos) << out;
  EXPECT_EQ(gcs(63, "param set MAV_SYS_ID 2.5", &out), 1) << out;
  EXPECT_NE(out.find("wrong type"), std::string::npos) << out;
  EXPECT_EQ(gcs(63, "param set MAV_RATE_ATT fast", &out), 2) << out;
  EXPECT_EQ(gcs(63, "param get A_NAME_LONGER_THAN_16", &out), 2) << out;
  EXPECT_EQ(gcs(63, "param", &out), 2) << out;
  // Refusals changed nothing; an accepted set is what a get reads back.
  ASSERT_EQ(gcs(63, "param set MAV_RATE_ATT 12.5", &out), 0) << out;
  EXPECT_NE(out.find("param set: accepted (MAV_RATE_ATT = 12.5 Hz)"), std::string::npos) << out;
  ASSERT_EQ(gcs(63, "param get MAV_RATE_ATT", &out), 0) << out;
  EXPECT_NE(out.find("MAV_RATE_ATT = 12.5 Hz"), std::string::npos) << out;
  ASSERT_EQ(gcs(63, "param set MAV_SYS_ID 7", &out), 0) << out;  // on the ground: any parameter
  // The whole table, in order, with the values set above.
  ASSERT_EQ(gcs(63, "param list", &out), 0) << out;
  const std::string total = std::to_string(apflight::param::kParamCount);
  EXPECT_NE(out.find("param list: " + total + " of " + total + " parameters"), std::string::npos)
      << out;
  std::istringstream lines(out);
  std::string line;
  int rows = 0;
  std::string previous;
  while (std::getline(lines, line)) {
    if (line.rfind("param list:", 0) == 0) continue;
    const std::string name = line.substr(0, line.find(' '));
    apflight::param::Id id{};
    EXPECT_TRUE(apflight::param::find(name, &id)) << line;
    EXPECT_EQ(static_cast<int>(id), rows) << line;  // table order
    ++rows;
  }
  EXPECT_EQ(rows, apflight::param::kParamCount);
  EXPECT_NE(out.find("\nMAV_RATE_ATT     12.5 Hz\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\nMAV_SYS_ID       7\n"), std::string::npos) << out;
  // No vehicle on domain 64.
  out.clear();
  EXPECT_EQ(apflight::test_support::run_command(
                dds_env() + "bin/apflight-gcs --domain 64 --timeout 1 param list", &out),
            3)
      << out;
}

// In the air only parameters declared in_flight change; a malformed request is refused by the
// bridge and counted, and the vehicle keeps flying.
TEST(DdsFlight, ParametersNotDeclaredInFlightAreRefusedInTheAir) {
  VehicleProcess vehicle("dds_param_air", 65,
                         "--airframe phi_theory --time-factor 4 --max-time 200");
  ASSERT_TRUE(vehicle.started());
  GcsLink link;
  ASSERT_TRUE(take_off_to_hold(link, 65, vehicle));
  std::string text;
  EXPECT_EQ(apflight::gcs::param_set(link, "MAV_SYS_ID", "2", 10.0), 1);
  EXPECT_EQ(apflight::gcs::param_set(link, "MAV_RATE_POS", "5", 10.0), 0);
  EXPECT_EQ(apflight::gcs::param_get(link, "MAV_RATE_POS", 10.0), 0);
  // By index (how apflight-gcs asks again for a value a list lost): the table's parameter, or
  // a refusal past its end.
  using apflight::msg::ParameterRequest;
  using apflight::msg::ParameterValue;
  std::vector<ParameterValue> values;
  link.set_observer([&](const apflight::gcs::Received& r) {
    if (r.entry->id == apflight::msg::TopicId::parameter_value)
      values.push_back(*static_cast<const ParameterValue*>(r.data));
  });
  auto answer_to = [&](uint32_t seq, ParameterValue* out) {
    for (const ParameterValue& v : values) {
      if (v.sequence != seq) continue;
      *out = v;
      return true;
    }
    return false;
  };
  ParameterValue v{};
  const uint32_t by_index = link.send_parameter_request(ParameterRequest::KIND_GET, "", 3);
  ASSERT_TRUE(poll_until(link, 10.0, [&] { return answer_to(by_index, &v); }));
  EXPECT_EQ(v.result, ParameterValue::RESULT_ACCEPTED);
  EXPECT_STREQ(v.name, apflight::param::kDefs[3].name);
  EXPECT_EQ(v.index, 3);
  const uint32_t past_end = link.send_parameter_request(
      ParameterRequest::KIND_GET, "", static_cast<uint16_t>(apflight::param::kParamCount));
  ASSERT_TRUE(poll_until(link, 10.0, [&] { return answer_to(past_end, &v); }));
  EXPECT_EQ(v.result, ParameterValue::RESULT_UNKNOWN);
  EXPECT_NE(std::string(v.reason_text).find("no parameter at index"), std::string::npos);
  link.set_observer({});
  // Malformed requests never reach the parameter table.
  const uint32_t rejected_before = link.bridge.rejected_in;
  const uint32_t bad_kind = link.send_parameter_request(9, "MAV_SYS_ID");
  ASSERT_NE(bad_kind, 0u);
  EXPECT_TRUE(poll_until(link, 10.0, [&] { return link.refused_by_bridge(bad_kind, &text); }));
  EXPECT_NE(text.find("unknown parameter request kind 9"), std::string::npos) << text;
  EXPECT_EQ(link.bridge.last_rejected_topic, DdsBridgeStatus::TOPIC_PARAMETER_REQUEST);
  const uint32_t nan_set = link.send_parameter_request(ParameterRequest::KIND_SET, "MAV_RATE_POS",
                                                       0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(poll_until(link, 10.0, [&] { return link.refused_by_bridge(nan_set, &text); }));
  EXPECT_EQ(link.bridge.rejected_by_reason[static_cast<int>(ov::Reason::kNonFinite)], 1u);
  EXPECT_EQ(link.bridge.rejected_in, rejected_before + 2);
  EXPECT_EQ(link.status.nav_state, CommanderStatus::NAV_HOLD);
  EXPECT_TRUE(link.wait_answer(link.send_command(VehicleCommand::CMD_LAND), 10.0, &text)) << text;
  EXPECT_TRUE(poll_until(link, 60.0, [&] { return !link.status.armed; }));
  // Landed: the parameter refused in the air may change now.
  EXPECT_EQ(apflight::gcs::param_set(link, "MAV_SYS_ID", "2", 10.0), 0);
  EXPECT_EQ(vehicle.wait(60.0), 0) << vehicle.log();
  EXPECT_FALSE(vehicle.metrics()["crashed"].get<bool>());
}
