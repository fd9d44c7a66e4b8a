// SPDX-License-Identifier: BSD-3-Clause
// End-to-end SITL flights through the real apflight-sitl binary (separate processes, the
// real plant, estimator, MPC and low-level loop), checked against the accuracy targets, and
// the determinism of lockstep runs (identical metrics and byte-identical ULog files).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/support/run_command.hpp"
#include "tests/support/sitl_flight.hpp"
#include "ulog/ulog_reader.hpp"

namespace fs = std::filesystem;
using apflight::test_support::build_dir;
using apflight::test_support::FlightRun;
using apflight::test_support::fly;

namespace {

std::vector<char> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void expect_circle_targets(const FlightRun& r) {
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(r.metrics.is_object()) << r.output;
  EXPECT_FALSE(r.metrics["crashed"].get<bool>()) << r.output;
  EXPECT_LE(r.metrics["rmse_m"].get<double>(), 0.35) << r.output;
  EXPECT_LE(r.metrics["maxae_m"].get<double>(), 1.0) << r.output;
  EXPECT_LE(r.metrics["max_sideslip_deg"].get<double>(), 5.0) << r.output;
  // No pitch oscillation hidden behind good position errors: the level-flight angle of attack
  // spreads by ~2 deg on these circles (8.8 deg in the alpha oscillation the moment observer
  // caused on lyu at 12 m/s with the constant kappa).
  EXPECT_LE(r.metrics["phases"]["level"]["alpha_deg"]["std"].get<double>(), 5.0) << r.output;
  EXPECT_GT(r.metrics["phases"]["level"]["alpha_deg"]["mean"].get<double>(), 10.0) << r.output;
  EXPECT_GE(r.metrics["peak_speed_mps"].get<double>(), 7.5) << r.output;
  EXPECT_EQ(r.metrics["mpc_failures"].get<long>(), 0) << r.output;
  EXPECT_EQ(r.metrics["deadline_misses"]["rate_ctrl"].get<long>(), 0) << r.output;
}

// Calls visit(topic, field) for every data record of the flight's ULog, in log order;
// field(name, k) reads element k of that record's field `name`.
template <typename Visit>
void for_each_ulog_record(const std::string& ulog_path, Visit visit) {
  const std::vector<char> bytes = read_bytes(ulog_path);
  apflight::ulog::Reader reader;
  std::string error;
  if (!reader.parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), &error)) {
    ADD_FAILURE() << error;
    return;
  }
  for (const auto& rec : reader.data()) {
    const auto& sub = reader.subscriptions().at(rec.msg_id);
    const auto& fmt = *sub.format;
    const auto field = [&](const char* name, int k = 0) {
      return reader.value(rec, fmt.fields[fmt.field_index(name)], k);
    };
    visit(sub.message_name, field);
  }
}

// Largest |rate_setpoint.external_moment_nm| while the plant is on the ground and while it is
// airborne (ground contact from sim_ground_truth, matched by log order).
struct ObserverOnGround {
  double on_ground_nm = 0.0;
  double airborne_nm = 0.0;
  int on_ground_samples = 0;
};
ObserverOnGround observer_moment_by_contact(const std::string& ulog_path) {
  ObserverOnGround r;
  bool contact = true;  // the flight starts on the ground
  for_each_ulog_record(ulog_path, [&](const std::string& topic, const auto& field) {
    if (topic == "sim_ground_truth") {
      contact = field("ground_contact", 0) != 0.0;
    } else if (topic == "rate_setpoint") {
      double m = 0.0;
      for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(field("external_moment_nm", k)));
      if (contact) {
        r.on_ground_nm = std::max(r.on_ground_nm, m);
        ++r.on_ground_samples;
      } else {
        r.airborne_nm = std::max(r.airborne_nm, m);
      }
    }
  });
  return r;
}

// The MPC's kappa (mpc_status.kappa_per_m_rad) per flight phase of the reference.
struct KappaByPhase {
  std::vector<double> forward, level;
};
KappaByPhase kappa_by_phase(const std::string& ulog_path) {
  KappaByPhase r;
  int phase = 0;  // of the newest trajectory_reference (published in the same MPC cycle)
  for_each_ulog_record(ulog_path, [&](const std::string& topic, const auto& field) {
    if (topic == "trajectory_reference") {
      phase = static_cast<int>(field("phase", 0));
    } else if (topic == "mpc_status") {
      const double k = field("kappa_per_m_rad", 0);
      if (phase == 1) r.forward.push_back(k);
      if (phase == 2) r.level.push_back(k);
    }
  });
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST(SitlFlight, HoverTakesOffHoldsAndLands) {
  const FlightRun r = fly("hover", "--scenario hover --airframe lyu_global");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(r.metrics["crashed"].get<bool>());
  EXPECT_LE(r.metrics["maxae_m"].get<double>(), 0.3) << r.output;
  EXPECT_LE(r.metrics["estimator"]["pos_rms_m"].get<double>(), 0.05) << r.output;
}

// The rate loop's moment observer (RC_DOB_HZ) runs in the air and is held at zero on the
// ground: there it learnt the ground reaction (-1.5 N m after touchdown) and would have released
// it at the next lift-off.
TEST(SitlFlight, MomentObserverIsHeldAtZeroOnTheGround) {
  const FlightRun r = fly("hover_observer", "--scenario hover --airframe lyu_global");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(r.metrics["crashed"].get<bool>());
  EXPECT_LE(r.metrics["maxae_m"].get<double>(), 0.3) << r.output;
  const ObserverOnGround obs = observer_moment_by_contact(r.out_dir + "/flight_000.ulg");
  EXPECT_GT(obs.on_ground_samples, 100);
  EXPECT_EQ(obs.on_ground_nm, 0.0);
  EXPECT_GT(obs.airborne_nm, 1e-3);
}

// 5.7 m/s of steady wind from the start: on the ground static friction holds the vehicle, so
// the accelerometer reads -g and the EKF aligns (before, it read the unbalanced aero force and
// the estimate never became valid); then the hover holds its position in the wind.
TEST(SitlFlight, HoverInSteadyWind) {
  const FlightRun r = fly("hover_wind", "--scenario hover --airframe lyu_global --wind 4,4,0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(r.metrics["crashed"].get<bool>()) << r.output;
  EXPECT_LE(r.metrics["maxae_m"].get<double>(), 1.0) << r.output;
  // The hold against the wind: 0.65 m RMSE without the MPC's low-speed disturbance estimate
  // (MPC_DIST_GAIN = 0), 0.26 m with it. Before the plant's sideslip moments these were 0.43 and
  // 0.04 m: this oblique wind now yaws the hovering vehicle about x_b (lyu_global's Cl: the
  // wing's centre of pressure moves towards the windward tip), against the motors' drag torque,
  // their only authority about that axis, which it saturates (sitl/airframes/README.md).
  EXPECT_LE(r.metrics["rmse_m"].get<double>(), 0.35) << r.output;
  EXPECT_GT(r.metrics["estimator"]["pos_rms_m"].get<double>(), 0.0) << r.output;
  EXPECT_LE(r.metrics["estimator"]["pos_rms_m"].get<double>(), 0.1) << r.output;
}

// What the wind estimate said over a flight (ULog wind_estimate records).
struct WindLog {
  int records = 0;
  bool pitot_used = false;    // pitot_in_use seen
  bool pitot_failed = false;  // pitot_failed at the end
  double max_model_wind_mps = 0.0;
};
WindLog wind_log(const std::string& ulog_path) {
  WindLog w;
  for_each_ulog_record(ulog_path, [&](const std::string& topic, const auto& field) {
    if (topic != "wind_estimate") return;
    ++w.records;
    w.pitot_used |= field("pitot_in_use", 0) != 0.0;
    w.pitot_failed = field("pitot_failed", 0) != 0.0;
    w.max_model_wind_mps =
        std::max(w.max_model_wind_mps,
                 std::hypot(field("model_wind_ned_mps", 0), field("model_wind_ned_mps", 1)));
  });
  return w;
}

// 4 m/s of crosswind on the 12 m/s circle (phi_theory): the onboard estimate converges within
// the flight and the vehicle flies coordinated with the air. Measured (docs/wind.md): MaxAE
// 0.34 m and an estimate 0.31 m/s RMS off the plant's wind; the wind-free stack
// (WND_EN=0) flies the same circle with 2.3 m.
TEST(SitlFlight, CircleInCrosswindWithTheOnboardWindEstimate) {
  const char* args = "--speed 12 --airframe phi_theory --wind 0,4,0";
  const FlightRun r = fly("wind_circle", args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LE(r.metrics["maxae_m"].get<double>(), 0.6) << r.output;
  const auto& we = r.metrics["wind_estimate"];
  EXPECT_LE(we["rms_error_mps"].get<double>(), 0.5) << r.output;
  EXPECT_GE(we["valid_s"].get<double>(), 0.0) << r.output;
  EXPECT_GE(we["converged_s"].get<double>(), 0.0) << r.output;
  const WindLog w = wind_log(r.out_dir + "/flight_000.ulg");
  EXPECT_GT(w.records, 100);
  EXPECT_NEAR(w.max_model_wind_mps, 4.0, 1.0);  // the models used it
  const FlightRun off = fly("wind_circle_off", std::string(args) + " --param WND_EN=0");
  ASSERT_TRUE(off.metrics.is_object()) << off.output;
  EXPECT_GT(off.metrics["maxae_m"].get<double>(), r.metrics["maxae_m"].get<double>()) << off.output;
}

// A pitot that sticks at the end of the forward transition is dropped by the wind estimate (its
// reading stops moving while the airspeed it should see moves) and the flight goes on without it.
TEST(SitlFlight, StuckPitotIsDroppedAndTheFlightContinues) {
  const FlightRun r = fly("pitot_stuck",
                          "--speed 12 --airframe phi_theory --wind 0,4,0 --param SIM_PITOT_EN=1 "
                          "--fault pitot_stuck@5:20");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(r.metrics["faults_as_expected"].get<bool>()) << r.output;
  // Measured 0.56 m (0.34 m without a pitot): the estimate it dragged before the drop
  // re-converges on the side force; the 4 m/s wind target is 1 m.
  EXPECT_LE(r.metrics["maxae_m"].get<double>(), 1.0) << r.output;
  const WindLog w = wind_log(r.out_dir + "/flight_000.ulg");
  EXPECT_TRUE(w.pitot_used);
  EXPECT_TRUE(w.pitot_failed);
}

TEST(SitlFlight, Circle8LyuGlobal) {
  expect_circle_targets(fly("circle8_lyu", "--speed 8 --airframe lyu_global"));
}
TEST(SitlFlight, Circle8MaBspline) {
  expect_circle_targets(fly("circle8_ma", "--speed 8 --airframe ma_bspline"));
}
TEST(SitlFlight, Circle8PhiTheory) {
  expect_circle_targets(fly("circle8_phi", "--speed 8 --airframe phi_theory"));
}

// A waypoint route in closed loop (sitl/scenarios/waypoints.yaml: a 90 deg turn at 8 m/s, a
// climb, a 3 s hover at a point, 30 s of trajectory): the circle's accuracy targets, and the
// flown trajectory is the route's (it ends hovering at the last point after a 3 s hover piece).
TEST(SitlFlight, WaypointRouteWithTurnClimbAndHold) {
  const FlightRun r = fly("waypoints_phi", "--scenario waypoints --airframe phi_theory");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(r.metrics["crashed"].get<bool>()) << r.output;
  EXPECT_LE(r.metrics["rmse_m"].get<double>(), 0.35) << r.output;
  EXPECT_LE(r.metrics["maxae_m"].get<double>(), 1.0) << r.output;
  EXPECT_EQ(r.metrics["mpc_failures"].get<long>(), 0) << r.output;
  std::ifstream f(r.out_dir + "/trajectory.json");
  const nlohmann::json traj = nlohmann::json::parse(f, nullptr, false);
  ASSERT_TRUE(traj.is_object());
  const auto& pieces = traj["pieces"];
  ASSERT_GT(pieces.size(), 2u);
  int holds = 0;
  for (const auto& p : pieces) holds += std::abs(p["duration_s"].get<double>() - 3.0) < 1e-9;
  EXPECT_EQ(holds, 1);
  // End of the last piece: sum of c_k T^k per axis.
  const auto& last = pieces.back();
  const double t_end = last["duration_s"].get<double>();
  double end[3] = {0.0, 0.0, 0.0};
  for (int k = 0; k < 8; ++k)
    for (int a = 0; a < 3; ++a)
      end[a] += last["coefficients"][k][a].get<double>() * std::pow(t_end, k);
  EXPECT_NEAR(end[0], 20.0, 1e-6);
  EXPECT_NEAR(end[1], 50.0, 1e-6);
  EXPECT_NEAR(end[2], -14.0, 1e-6);
}

// A route the planner refuses is bad input: exit 2, the reason printed, nothing flown.
TEST(SitlFlight, RefusedRouteExitsWith2AndSaysWhy) {
  const std::string path = build_dir() + "/test_runs/steep_route.yaml";
  fs::create_directories(build_dir() + "/test_runs");
  std::ofstream(path) << "name: steep\nstart_ned_m: [0, 0, -10]\npath:\n  type: waypoints\n"
                         "  waypoints:\n    - ned_m: [40, 0, -30]\n";
  const FlightRun r = fly("steep_route", "--scenario " + path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("climb_too_steep"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("climbs at 26.6 deg"), std::string::npos) << r.output;
}

// kappa follows the c_z slope the estimator learns, airframe by airframe: at 12 m/s lyu_global
// flies on the post-stall plateau of its c_z(alpha) (slope ~ 0: kappa at its least-negative
// bound, -0.03), phi_theory's flat plate has a slope of ~ -0.10 there (learnt: -0.103). The first
// transition starts on the fallback (MPC_KAPPA, nothing learnt yet); MPC_KAPPA_EST = 0 keeps it
// throughout.
TEST(SitlFlight, MpcKappaFollowsTheLearntSlope) {
  const FlightRun lyu = fly("kappa_lyu", "--speed 12 --airframe lyu_global");
  const FlightRun phi = fly("kappa_phi", "--speed 12 --airframe phi_theory");
  const FlightRun fixed =
      fly("kappa_fixed", "--speed 12 --airframe lyu_global --param MPC_KAPPA_EST=0");
  for (const FlightRun* r : {&lyu, &phi, &fixed}) {
    ASSERT_EQ(r->exit_code, 0) << r->output;
    EXPECT_FALSE(r->metrics["crashed"].get<bool>()) << r->output;
  }
  const KappaByPhase k_lyu = kappa_by_phase(lyu.out_dir + "/flight_000.ulg");
  const KappaByPhase k_phi = kappa_by_phase(phi.out_dir + "/flight_000.ulg");
  const KappaByPhase k_fixed = kappa_by_phase(fixed.out_dir + "/flight_000.ulg");
  ASSERT_GT(k_lyu.level.size(), 100u);
  ASSERT_GT(k_phi.level.size(), 100u);
  ASSERT_GT(k_fixed.level.size(), 100u);
  EXPECT_GT(median(k_lyu.level), -0.05);
  EXPECT_LT(median(k_phi.level), -0.09);
  EXPECT_GT(median(k_phi.level), -0.2);
  for (const KappaByPhase* k : {&k_lyu, &k_phi}) {
    ASSERT_FALSE(k->forward.empty());
    EXPECT_EQ(k->forward.front(), -0.1);  // the fallback before anything is learnt
    for (const double v : k->level) {
      EXPECT_GE(v, -0.3);
      EXPECT_LE(v, -0.03);
    }
  }
  for (const double v : k_fixed.level) EXPECT_EQ(v, -0.1);
  // the learnt kappa is the better one where the constant is far off (lyu's plateau)
  EXPECT_LT(lyu.metrics["rmse_m"].get<double>(), fixed.metrics["rmse_m"].get<double>());
}

// Estimator targets in the loop (12 m/s circle, default noise): position / velocity /
// attitude error, a 5 s GNSS outage in level flight (estimate stays valid, flagged as dead
// reckoning, <= 2 m error at the GNSS return, recovered within 2 s) and a 50 m GNSS spike
// (rejected, estimate moved <= 0.1 m).
TEST(SitlFlight, EstimatorMeetsItsTargetsThroughGnssOutageAndSpike) {
  const FlightRun clean = fly("est_clean", "--speed 12 --airframe lyu_global");
  ASSERT_EQ(clean.exit_code, 0) << clean.output;
  EXPECT_LE(clean.metrics["estimator"]["pos_rms_m"].get<double>(), 0.05);
  EXPECT_LE(clean.metrics["estimator"]["vel_rms_mps"].get<double>(), 0.05);
  EXPECT_LE(clean.metrics["estimator"]["att_rms_deg"].get<double>(), 1.0);

  const FlightRun r =
      fly("est_faults",
          "--speed 12 --airframe lyu_global --fault gnss_outage@5:5 --fault gnss_spike@12:50");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(r.metrics["crashed"].get<bool>());
  ASSERT_EQ(r.metrics["faults"].size(), 2u);
  const auto& outage = r.metrics["faults"][0];
  EXPECT_TRUE(outage["injected"].get<bool>());
  EXPECT_TRUE(outage["valid_throughout"].get<bool>());
  EXPECT_TRUE(outage["dead_reckoning_flagged"].get<bool>());
  EXPECT_LE(outage["error_at_end_m"].get<double>(), 2.0);
  EXPECT_GE(outage["recovered_after_s"].get<double>(), 0.0);
  EXPECT_LE(outage["recovered_after_s"].get<double>(), 2.0);
  const auto& spike = r.metrics["faults"][1];
  EXPECT_TRUE(spike["injected"].get<bool>());
  EXPECT_LE(spike["max_error_m"].get<double>() - spike["baseline_error_m"].get<double>(), 0.1);
  EXPECT_TRUE(r.metrics["faults_as_expected"].get<bool>());
}

TEST(SitlFlight, SameSeedGivesIdenticalMetricsAndUlog) {
  const FlightRun a = fly("det_a", "--scenario hover --seed 7");
  const FlightRun b = fly("det_b", "--scenario hover --seed 7");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  nlohmann::json ma = a.metrics, mb = b.metrics;
  // wall-clock measurements are the only fields allowed to differ
  for (auto* m : {&ma, &mb}) {
    m->erase("wall_s");
    m->erase("realtime_factor");
    m->erase("mpc_solve_us");
    m->erase("plan_ms");
  }
  EXPECT_EQ(ma.dump(), mb.dump());
  const auto la = read_bytes(a.out_dir + "/flight_000.ulg");
  const auto lb = read_bytes(b.out_dir + "/flight_000.ulg");
  ASSERT_GT(la.size(), 1000u);
  EXPECT_TRUE(la == lb) << "ULog files differ (" << la.size() << " vs " << lb.size() << " bytes)";
  // and a different seed gives a different flight (the test above could not pass vacuously)
  const FlightRun c = fly("det_c", "--scenario hover --seed 8");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_FALSE(read_bytes(c.out_dir + "/flight_000.ulg") == la);
}

TEST(SitlFlight, BadInputIsRejectedWithExitCode2) {
  EXPECT_EQ(fly("bad1", "--airframe no_such_airframe").exit_code, 2);
  EXPECT_EQ(fly("bad2", "--scenario no_such_scenario").exit_code, 2);
  EXPECT_EQ(fly("bad3", "--param MPC_STAGES=1000").exit_code, 2);
  EXPECT_EQ(fly("bad4", "--wind 1,2").exit_code, 2);
  EXPECT_EQ(fly("bad5", "--fault gnss_outage@-1:5").exit_code, 2);
  EXPECT_EQ(fly("bad6", "--fault magnet_storm@3:1").exit_code, 2);
  EXPECT_EQ(fly("bad7", "--fault imu_clip@3:0.5").exit_code, 2);
  EXPECT_EQ(fly("bad8", "--fault mag_disturb@3:400").exit_code, 2);
}

// A malformed --wind or --turbulence value: exit 2 (not CLI11's own codes, e.g. 106 for a
// failed validator) and the expected format on stderr, before anything is planned or flown.
TEST(SitlFlight, MalformedWindOrTurbulenceExitsWith2AndSaysTheFormat) {
  for (const char* wind : {"1,2", "1,2,3,4", "0,4x,0", "north", "0,,0", "nan,0,0", "1e999,0,0"}) {
    const FlightRun r = fly("bad_wind", std::string("--wind ") + wind);
    EXPECT_EQ(r.exit_code, 2) << wind << ": " << r.output;
    EXPECT_NE(r.output.find("expected N,E,D"), std::string::npos) << wind << ": " << r.output;
    EXPECT_FALSE(r.metrics.is_object()) << wind;
  }
  for (const char* turbulence : {"severe", "Light", "7.7", "\"\""}) {
    const FlightRun r = fly("bad_turbulence", std::string("--turbulence ") + turbulence);
    EXPECT_EQ(r.exit_code, 2) << turbulence << ": " << r.output;
    EXPECT_NE(r.output.find("expected none | light | moderate"), std::string::npos)
        << turbulence << ": " << r.output;
  }
  // A missing value is CLI11's parse error: also 2, with its message.
  for (const char* args : {"--wind", "--turbulence"}) {
    const FlightRun r = fly("bad_missing", args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(args), std::string::npos) << r.output;
  }
}
