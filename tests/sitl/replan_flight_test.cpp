// SPDX-License-Identifier: BSD-3-Clause
// Replanning in flight, closed loop: apflight-sitl (a second process: plant, estimator, MPC,
// commander and the planner module) flies a circle and uploads a mission at cruise speed
// (--replan-every); the vehicle replans from its active reference and hands over. Bad uploads
// are refused with the reason and the flight in progress goes on unchanged.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>

#include "tests/support/sitl_flight.hpp"

namespace fs = std::filesystem;
using apflight::test_support::build_dir;
using apflight::test_support::FlightRun;
using apflight::test_support::fly;

namespace {

const char* kCircle = "--scenario circle --speed 12 --airframe lyu_global ";

std::string ulog_bytes(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".ulg") {
      std::ifstream f(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << f.rdbuf();
      return ss.str();
    }
  }
  return {};
}

void expect_flown(const FlightRun& r) {
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(r.metrics.is_object()) << r.output;
  EXPECT_FALSE(r.metrics["crashed"].get<bool>()) << r.output;
  EXPECT_LE(r.metrics["rmse_m"].get<double>(), 0.35) << r.output;
  EXPECT_LE(r.metrics["maxae_m"].get<double>(), 1.0) << r.output;
  EXPECT_EQ(r.metrics["mpc_failures"].get<long>(), 0) << r.output;
}

}  // namespace

// The circle is re-uploaded 6 s into it (level flight at 12 m/s): the new plan flies from the
// active reference back round to the circle's start and the whole circle again. No step in
// the reference at the hand-over, tracking within the targets after it, the hand-over in the
// log.
TEST(ReplanFlight, ReplanAtCruiseSpeedHandsOverWithoutAStep) {
  const FlightRun r = fly("replan_cruise", std::string(kCircle) + "--replan-every 6");
  expect_flown(r);
  const auto& replans = r.metrics["replans"];
  ASSERT_EQ(replans.size(), 1u) << r.output;
  const auto& e = replans[0];
  ASSERT_TRUE(e["accepted"].get<bool>()) << e.dump();
  ASSERT_TRUE(e["jump_measured"].get<bool>()) << e.dump();
  EXPECT_GT(e["handover_speed_mps"].get<double>(), 11.0) << e.dump();  // at cruise speed
  EXPECT_LE(e["jump_position_m"].get<double>(), 0.01) << e.dump();
  EXPECT_LE(e["jump_velocity_mps"].get<double>(), 0.1) << e.dump();
  EXPECT_LE(e["jump_acceleration_mps2"].get<double>(), 0.5) << e.dump();
  EXPECT_GE(e["after_handover_samples"].get<long>(), 190) << e.dump();  // 2 s at 100 Hz
  EXPECT_LE(e["after_handover_maxae_m"].get<double>(), 1.0) << e.dump();
  EXPECT_GT(e["plan_ms"].get<double>(), 0.0);
  // Flew the new plan: a whole circle after the hand-over 6 s in.
  EXPECT_GT(r.metrics["tracking_s"].get<double>(), 6.0 + r.metrics["trajectory_s"].get<double>());
  const std::string log = ulog_bytes(r.out_dir);
  EXPECT_NE(log.find("commander: hand-over to trajectory 2 (from 1)"), std::string::npos);
}

// A mission the planner cannot parse, and a plan over the time budget: refused with the
// reason, no hand-over, the circle flown as planned.
TEST(ReplanFlight, RefusedReplansLeaveTheFlightUnchanged) {
  const std::string bad = build_dir() + "/test_runs/replan_bad_mission.yaml";
  fs::create_directories(build_dir() + "/test_runs");
  std::ofstream(bad) << "name: bad\npath: {type: spiral}\n";
  for (const auto& [name, args, reason] :
       {std::tuple<std::string, std::string, std::string>{"replan_unparsable",
                                                          "--replan-mission " + bad, "scenario"},
        {"replan_too_slow", "--param PLN_MAX_MS=0.001", "ms allowed"}}) {
    const FlightRun r = fly(name, std::string(kCircle) + "--replan-every 6 " + args);
    expect_flown(r);
    const auto& replans = r.metrics["replans"];
    ASSERT_EQ(replans.size(), 1u) << r.output;
    EXPECT_TRUE(replans[0]["answered"].get<bool>()) << name;
    EXPECT_FALSE(replans[0]["accepted"].get<bool>()) << name;
    EXPECT_NE(replans[0]["reason"].get<std::string>().find(reason), std::string::npos)
        << replans[0].dump();
    // The first plan, to its end, and nothing more.
    EXPECT_NEAR(r.metrics["tracking_s"].get<double>(), r.metrics["trajectory_s"].get<double>(),
                0.2);
    EXPECT_EQ(ulog_bytes(r.out_dir).find("hand-over to trajectory"), std::string::npos) << name;
  }
}
