// SPDX-License-Identifier: BSD-3-Clause
// apflight-sitl: the whole stack against the simulated vehicle, in lockstep, or with
// --realtime on real-time work-queue threads (SCHED_FIFO, mlockall, WQ_CPU_* pinning, as on a
// board) against the plant paced by the wall clock; then the work-queue status table (rate, run
// time, latency and period jitter p99, deadline misses) is printed and saved in metrics.json.
//
//   apflight-sitl --scenario circle --speed 12 --airframe lyu_global --out out/sitl
//
// Plans (or loads) the trajectory, then flies: arm, take off, hover, the full-envelope
// trajectory, hover, land, disarm. Writes DIR/metrics.json, the ULog, the trajectory and the
// figures; prints a metrics table. Exit status: 0 flown, 1 crashed or failed, 2 bad input.
// With --offboard there is no script: the DDS bridge and the MAVLink link run and a ground
// station flies it. With --hitl only the plant and the sensors run here, paced by the wall
// clock; the board (apflight --hitl) flies them over the HITL link (docs/hitl.md).
#include <unistd.h>
#include <CLI/CLI.hpp>

#include "cli/cli_parse.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "aero/airframe_loader.hpp"
#include "apflight/msg/topics.hpp"
#include "apflight_sitl/active_reference.hpp"
#include "apflight_sitl/crash_check.hpp"
#include "apflight_sitl/faults.hpp"
#include "apflight_sitl/flight_metrics.hpp"
#include "apflight_sitl/flight_operator.hpp"
#include "apflight_sitl/flight_plots.hpp"
#include "apflight_sitl/hitl_flight.hpp"
#include "apflight_sitl/invariants.hpp"
#include "apflight_sitl/offboard_flight.hpp"
#include "apflight_sitl/replan_script.hpp"
#include "bus/field_vector.hpp"
#include "bus/topic.hpp"
#include "mavlink/mission_items.hpp"
#include "mavlink/mission_protocol.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "planner/planner.hpp"
#include "planner/route.hpp"
#include "planner/scenario.hpp"
#include "time/clock.hpp"
#include "trajectory/flight_phases.hpp"
#include "trajectory/trajectory_json.hpp"
#include "trajectory_msg/mission_text.hpp"
#include "vehicle/sitl_vehicle.hpp"
#include "vehicle/vehicle_params.hpp"
#include "work_queue/work_queue.hpp"
#include "work_queue_status/status_json.hpp"
#include "work_queue_status/thread_options.hpp"

#ifndef APFLIGHT_SOURCE_DIR
#define APFLIGHT_SOURCE_DIR "."
#endif
#ifndef APFLIGHT_BIN_DIR
#define APFLIGHT_BIN_DIR "."
#endif

namespace fs = std::filesystem;
using namespace apflight;

namespace {

struct Options {
  std::string scenario = "circle";
  std::string scenario_dir = std::string(APFLIGHT_SOURCE_DIR) + "/sitl/scenarios";
  double speed_mps = 12.0;
  double radius_m = 0.0;
  std::string airframe = "lyu_global";
  std::string airframe_file;
  std::string wind = "0,0,0";
  std::string turbulence = "none";
  std::string estimator = "ekf";
  std::string controller = "ap-mpc";
  std::string sensors = "default";
  uint64_t seed = 1;
  bool realtime = false;
  std::string out = "out/sitl";
  std::string trajectory_file;
  std::string params_file = std::string(APFLIGHT_SOURCE_DIR) + "/boards/sitl/default.params.yaml";
  std::vector<std::string> param_overrides;
  std::vector<std::string> faults;
  bool plots = true;
  bool quiet = false;
  bool offboard = false;
  std::string mavlink_serial;  // serial device of the MAVLink link
  std::string hitl;            // HITL link: plant and sensors only, the board flies them
  std::vector<std::string> hitl_gaps;
  sitl_app::OffboardOptions offboard_options;
  double replan_every_s = 0.0;
  int replan_count = 1;
  std::string replan_mission;  // scenario name or path; empty: the flight's scenario
};

// --controller names in the order of the CTL_CONTROLLER values.
const std::vector<std::string> kControllers = {"ap-mpc", "phi-mpc", "hf-mpc", "cascaded-pid",
                                               "linear-transition"};

// Exactly three finite numbers separated by commas (blanks around them allowed).
bool parse_vec3(const std::string& s, Eigen::Vector3d* v) {
  const char* p = s.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    (*v)[i] = std::strtod(p, &end);
    if (end == p) return false;
    p = end;
    while (*p == ' ' || *p == '\t') ++p;
    if (i < 2 && *p++ != ',') return false;
  }
  return *p == '\0' && v->allFinite();
}

// --turbulence: the MIL-F-8785C low-altitude intensities by the wind speed at 20 ft (W20).
struct TurbulenceLevel {
  const char* name;
  double w20_mps;  // 0: no turbulence
};
constexpr TurbulenceLevel kTurbulenceLevels[] = {{"none", 0.0}, {"light", 7.7}, {"moderate", 15.4}};

bool parse_turbulence(const std::string& s, double* w20_mps) {
  for (const TurbulenceLevel& level : kTurbulenceLevels) {
    if (s == level.name) {
      *w20_mps = level.w20_mps;
      return true;
    }
  }
  return false;
}

int fail_input(const std::string& what) {
  std::fprintf(stderr, "apflight-sitl: %s\n", what.c_str());
  return 2;
}

// The simulator stands in for the sensor drivers: above every work queue when permitted.
void raise_simulator_priority() {
  if (!work_queue_status::raise_to_driver_priority())
    std::fprintf(stderr, "apflight-sitl: warning: SCHED_FIFO refused for the simulator thread\n");
}

uint64_t deadline_misses(wq::QueueId q) {
  auto& queue = wq::WorkQueueManager::instance().queue(q);
  uint64_t n = 0;
  for (int i = 0; i < queue.item_count(); ++i) n += queue.item(i)->stats().deadline_misses;
  return n;
}

void add_flight_options(CLI::App& app, Options& o) {
  app.add_option("--scenario", o.scenario, "scenario name (sitl/scenarios) or YAML path");
  app.add_option("--scenario-dir", o.scenario_dir, "directory of scenario files");
  app.add_option("--speed", o.speed_mps, "cruise speed [m/s]")->check(CLI::Range(0.5, 40.0));
  app.add_option("--radius", o.radius_m, "circle / figure-eight radius [m] (0: scenario's)");
  app.add_option("--airframe", o.airframe, "phi_theory | ma_bspline | lyu_global");
  app.add_option("--airframe-file", o.airframe_file,
                 "fly this airframe file (any of the three formats, sitl/airframes/README.md) "
                 "instead of --airframe; its vehicle section is the plant's mass, inertia and "
                 "motors (the firmware keeps its VEH_* belief)");
  app.add_option("--wind", o.wind, "constant wind N,E,D [m/s], e.g. 0,4,0");
  app.add_option("--turbulence", o.turbulence,
                 "Dryden turbulence (MIL-F-8785C low altitude, seeded by --seed): none | light "
                 "(W20 = 7.7 m/s) | moderate (W20 = 15.4 m/s)");
  app.add_option("--estimator", o.estimator, "ekf | truth")->check(CLI::IsMember({"ekf", "truth"}));
  app.add_option("--controller", o.controller,
                 "ap-mpc | phi-mpc | hf-mpc | cascaded-pid | linear-transition")
      ->check(CLI::IsMember(kControllers));
  app.add_option("--sensors", o.sensors, "default | ideal")
      ->check(CLI::IsMember({"default", "ideal"}));
  app.add_option("--seed", o.seed, "random seed of sensors and wind");
  app.add_flag("--realtime", o.realtime,
               "real-time mode: work-queue threads (SCHED_FIFO when permitted) against the "
               "plant paced by the wall clock; prints the work-queue status table");
  app.add_option("--out", o.out, "output directory");
  app.add_option("--trajectory", o.trajectory_file, "fly this trajectory JSON instead of planning");
  app.add_option("--params", o.params_file, "board parameter file");
  app.add_option("--param", o.param_overrides, "NAME=VALUE parameter override (repeatable)");
  app.add_option("--fault", o.faults,
                 "KIND@T:ARG, T s after mission start (repeatable): gnss_outage@T:S, "
                 "gnss_spike@T:M, gyro_bias@T:DEG_S, accel_bias@T:M_S2, gyro_spike@T:RAD_S, "
                 "motor_eff@T:E, gust@T:M_S, mpc_fail@T:CYCLES, mpc_overrun@T:CYCLES, "
                 "link_loss@T:S, pitot_stuck@T:S, pitot_blocked@T:S, pitot_nan@T:S, "
                 "gnss_drift@T:M, gnss_degrade@T:S, baro_step@T:M, mag_disturb@T:DEG, "
                 "imu_clip@T:G")
      ->take_all();
  app.add_flag("!--no-plots", o.plots, "skip the figures");
  app.add_flag("--quiet", o.quiet, "no progress line");
}

void add_link_options(CLI::App& app, Options& o) {
  app.add_flag("--offboard", o.offboard,
               "no scripted operator: run the DDS bridge and the MAVLink link (UDP, MAV_UDP_PORT) "
               "and wait to be flown over DDS or MAVLink");
  app.add_option("--mavlink-serial", o.mavlink_serial,
                 "also run the MAVLink link on this serial device (telemetry radio), at "
                 "MAV_SER_BAUD")
      ->check(CLI::ExistingPath);
  app.add_option("--hitl", o.hitl,
                 "hardware in the loop: only the plant and the sensors, paced by the wall clock, "
                 "on this link to a board running apflight --hitl: a serial device (at "
                 "HIL_SER_BAUD), udp:HOST:PORT (listens on PORT) or pty (a new pseudo-terminal; "
                 "its device is printed and written to DIR/hitl_device). A hover scenario is "
                 "flown by a scripted operator over the HITL link's MAVLink, a trajectory over "
                 "the board's DDS link (DDS_DOMAIN); --offboard leaves it to a ground station");
  app.add_option("--hitl-gap", o.hitl_gaps,
                 "--hitl: T:S, no sensor samples for S s from T s after the vehicle holds its "
                 "take-off height (repeatable)");
  app.add_option("--time-factor", o.offboard_options.time_factor,
                 "--offboard: simulated seconds per wall-clock second")
      ->check(CLI::Range(0.1, 20.0));
  app.add_option("--max-time", o.offboard_options.max_sim_s,
                 "--offboard: stop after this many simulated seconds")
      ->check(CLI::Range(1.0, 36000.0));
  app.add_option("--replan-every", o.replan_every_s,
                 "upload a mission every S s of the mission (0: never): the vehicle replans in "
                 "flight from its active reference")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--replan-count", o.replan_count, "number of --replan-every uploads")
      ->check(CLI::Range(1, 100));
  app.add_option("--replan-mission", o.replan_mission,
                 "scenario name or YAML path uploaded by --replan-every, sent as it is (its own "
                 "speed_mps) (default: the flight's scenario file)");
}

// What the options make of the world: faults, wind, turbulence.
struct Setup {
  std::vector<sitl_app::Fault> faults;
  Eigen::Vector3d wind_ned = Eigen::Vector3d::Zero();
  double turbulence_w20_mps = 0.0;
};

// Parameters, faults, wind. Returns 0, or the exit status of bad input (said on stderr).
int apply_options(const Options& o, Setup* s) {
  std::string err;
  // MAVLink: on with --offboard or --mavlink-serial; a scripted flight runs it otherwise only when
  // for a ground station to watch (commands stay the script's).
  param::set(param::Id::MAV_EN, 0.0);
  if (!o.params_file.empty() && !param::load_file(o.params_file, &err)) return fail_input(err);
  for (const std::string& kv : o.param_overrides) {
    if (!param::set_from_assignment(kv, &err)) return fail_input("--param " + kv + ": " + err);
  }
  param::set(param::Id::EST_SOURCE, o.estimator == "truth" ? 1.0 : 0.0);
  param::set(param::Id::CTL_CONTROLLER,
             static_cast<double>(std::find(kControllers.begin(), kControllers.end(), o.controller) -
                                 kControllers.begin()));
  // The offboard link runs only when something outside is to fly the vehicle: scripted
  // flights stay deterministic and off the network. With --hitl the board has the links.
  const bool offboard_here = o.offboard && o.hitl.empty();
  param::set(param::Id::DDS_EN, offboard_here ? 1.0 : 0.0);
  if (offboard_here || !o.mavlink_serial.empty()) param::set(param::Id::MAV_EN, 1.0);
  // SITL stays on loopback unless told otherwise (CYCLONEDDS_URI).
  if ((offboard_here || !o.hitl.empty()) && std::getenv("CYCLONEDDS_URI") == nullptr) {
    const std::string uri =
        std::string("file://") + APFLIGHT_SOURCE_DIR + "/config/dds/cyclonedds_loopback.xml";
    setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  }
  if (!o.hitl.empty() && !o.faults.empty())
    return fail_input(
        "--fault is not available with --hitl (the board's side is not here); "
        "--hitl-gap injects sensor gaps");
  for (const std::string& spec : o.faults) {
    sitl_app::Fault f;
    if (!sitl_app::parse_fault(spec, &f, &err)) return fail_input(err);
    // Firmware-side faults use the failure-injection command, which needs SYS_FAILURE_EN.
    if (sitl_app::needs_failure_injection(f.kind)) param::set(param::Id::SYS_FAILURE_EN, 1.0);
    s->faults.push_back(f);
  }
  if (!parse_vec3(o.wind, &s->wind_ned)) {
    return fail_input("bad --wind '" + o.wind +
                      "': expected N,E,D, three numbers in m/s separated by commas (e.g. 0,4,0)");
  }
  if (!parse_turbulence(o.turbulence, &s->turbulence_w20_mps)) {
    return fail_input("bad --turbulence '" + o.turbulence + "': expected none | light | moderate");
  }
  // A bad airframe file is refused before the planning (SitlVehicle::init loads it to fly).
  if (!o.airframe_file.empty() && !aero::load_airframe_file(o.airframe_file, &err)) {
    return fail_input(err);
  }
  return 0;
}

// The scenario and the trajectory flown (planned, loaded, or none for --offboard).
struct Flight {
  planner::Scenario scenario;
  sitl_app::ReplanOptions replan_options;
  trajectory::PolyTrajectory traj;
  double plan_ms = 0.0;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  trajectory::FlightPhaseTimes phase_times;
};

// ---- scenario and trajectory
int prepare_flight(const Options& o, Flight* f) {
  std::string err;
  planner::ScenarioOverrides ov;
  ov.speed_mps = o.speed_mps;
  if (o.radius_m > 0.0) ov.radius_m = o.radius_m;
  const planner::ScenarioLoadResult sc =
      planner::load_scenario_file(planner::scenario_path(o.scenario_dir, o.scenario), ov);
  if (!sc.ok) return fail_input(sc.error);
  f->scenario = sc.scenario;
  f->replan_options.every_s = o.replan_every_s;
  f->replan_options.count = o.replan_count;
  if (o.replan_every_s > 0.0) {
    const std::string path = planner::scenario_path(
        o.scenario_dir, o.replan_mission.empty() ? o.scenario : o.replan_mission);
    if (!trajectory_msg::read_mission_text(path, &f->replan_options.mission_yaml, &err))
      return fail_input("--replan-mission: " + err);
  }
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) return fail_input("cannot create " + o.out + ": " + ec.message());
  const bool ground_station_brings_it = o.offboard && o.hitl.empty();
  if (ground_station_brings_it) {
    // The ground station brings the trajectory; the vehicle starts at the origin.
  } else if (!o.trajectory_file.empty()) {
    const auto r = trajectory::read_trajectory_file(o.trajectory_file);
    if (!r.ok) return fail_input(r.error);
    f->traj = r.file.trajectory;
  } else {
    const planner::PlanResult pr = planner::plan_scenario(sc.scenario);
    if (!pr.ok)
      return fail_input(std::string("plan refused (") + planner::to_string(pr.refusal) +
                        "): " + pr.error);
    f->traj = pr.trajectory;
    f->plan_ms = pr.plan_ms;
  }
  if (!ground_station_brings_it) {
    const std::string path = o.out + "/trajectory.json";
    const nlohmann::json planner_params = {{"scenario", sc.scenario.name},
                                           {"speed_mps", o.speed_mps}};
    if (!trajectory::write_trajectory_file(path, f->traj, planner_params, &err))
      return fail_input(err);
  }
  f->start = f->traj.num_pieces() > 0 ? f->traj.position(0.0) : Eigen::Vector3d::Zero();
  f->phase_times = trajectory::flight_phase_times(f->traj);
  return 0;
}

// ---- vehicle
sitl::SitlVehicleConfig vehicle_config(Options& o, const Setup& s, const Flight& f) {
  sitl::SitlVehicleConfig vc = sitl::SitlVehicleConfig::from_params();
  vc.airframe = o.airframe;
  vc.airframe_file = o.airframe_file;
  if (!o.airframe_file.empty()) o.airframe = fs::path(o.airframe_file).stem().string();
  vc.seed = o.seed;
  vc.wind.constant_ned_mps = s.wind_ned;
  vc.wind.turbulence.enabled = s.turbulence_w20_mps > 0.0;
  vc.wind.turbulence.wind_speed_at_6m_mps = s.turbulence_w20_mps;
  vc.wind.turbulence.seed = o.seed * 1000 + 5;  // its own stream, as each sensor's (SitlVehicle)
  if (o.sensors == "ideal") vc.noise = sitl::sensors::SensorNoise::ideal();
  vc.start_position_ned_m = Eigen::Vector3d(f.start.x(), f.start.y(), 0.0);
  return vc;
}

// ---- firmware: the modules in this process (not with --hitl: the board runs them).
int start_firmware(const Options& o, const std::string& airframe_model_file) {
  if (!o.realtime) time::enable_lockstep(0);
  module::StartContext ctx;
  ctx.output_dir = o.out.c_str();
  ctx.lockstep = !o.realtime;
  ctx.airframe_model_file = airframe_model_file.c_str();
  ctx.mavlink_serial_device = o.mavlink_serial.c_str();
  for (int i = 0; i < module::kModuleCount; ++i) {
    module::Module* m = module::kModules[i].factory();
    if (!m->start(ctx)) return fail_input(std::string("module ") + m->name() + " failed to start");
  }
  return 0;
}

void stop_firmware() {
  for (int i = module::kModuleCount - 1; i >= 0; --i) module::kModules[i].factory()->stop();
}

// --hitl with a waypoint route: the operator uploads it over the link as a MAVLink mission once
// the vehicle has held its start for a few seconds; the board plans it.
bool hitl_mission(const Flight& f, sitl_app::HitlFlightOptions* h) {
  constexpr double kSettle_s = 3.0;
  const mavlink::Home home{param::get(param::Id::MAV_HOME_LAT), param::get(param::Id::MAV_HOME_LON),
                           param::get(param::Id::MAV_HOME_ALT)};
  h->mission.resize(mavlink::MissionProtocol::kMaxItems);
  const std::size_t n =
      mavlink::scenario_to_mission_items(f.scenario, home, h->mission.data(), h->mission.size());
  h->mission.resize(n);
  for (const planner::WaypointSpec& w : f.scenario.path.waypoints) {
    h->waypoints.push_back(
        {w.position_ned_m, w.corridor_half_width_m.value_or(f.scenario.corridor_half_size_m.x())});
  }
  h->mission_duration_s = f.traj.total_duration_s();
  h->hold_s = kSettle_s;
  return n > 0;
}

// --hitl: the scenario, flown by the board.
int run_hitl_flight(const Options& o, const Flight& f, sitl::SitlVehicle& vehicle) {
  sitl_app::HitlFlightOptions h;
  std::string err;
  for (const std::string& g : o.hitl_gaps) {
    sitl_app::SensorGap gap;
    if (!sitl_app::parse_sensor_gap(g, &gap, &err)) return fail_input(err);
    h.gaps.push_back(gap);
  }
  // A hover is the HITL link's operator's (take-off, hold, land), and so is a waypoint route (a
  // MAVLink mission on the same link); a trajectory the DDS ground station's, on the board's
  // DDS_DOMAIN.
  if (f.scenario.path.type == planner::PathType::kWaypoints) {
    if (!hitl_mission(f, &h)) return fail_input("--hitl: the route does not fit in a mission");
  } else if (f.scenario.path.type != planner::PathType::kHover) {
    h.dds_domain = param::get_int(param::Id::DDS_DOMAIN);
    h.trajectory = f.traj;
  }
  h.link = o.hitl;
  h.baud = param::get_int(param::Id::HIL_SER_BAUD);
  h.scripted = !o.offboard;
  h.hover_point_ned_m = f.start;
  if (h.mission.empty()) h.hold_s = f.traj.total_duration_s();  // the hover
  h.max_s = o.offboard ? o.offboard_options.max_sim_s : f.traj.total_duration_s() + 150.0;
  h.out = o.out;
  h.quiet = o.quiet;
  return sitl_app::run_hitl(h, vehicle);
}

struct ScriptedRun {
  sitl_app::FlightMetrics metrics;
  sitl_app::InvariantMonitor invariants;
  wq::MicrosHistogram sim_wake_late;
  uint64_t t_start_us = 0;
  uint64_t t_us = 0;
  double wall_s = 0.0;
  ScriptedRun(double max_thrust_n, bool lockstep) : invariants(max_thrust_n, lockstep) {}
};

bool airborne_phase(const sitl_app::FlightOperator& op) {
  return op.phase() == sitl_app::OperatorPhase::kSettleBeforeMission ||
         op.phase() == sitl_app::OperatorPhase::kMission ||
         op.phase() == sitl_app::OperatorPhase::kSettleAfterMission;
}

// The firmware's side each step: MPC timing and status, tracking, estimator, faults.
class FirmwareObserver {
 public:
  FirmwareObserver(const Options& o, const Setup& s, sitl_app::FaultInjector& injector)
      : o_(o), s_(s), injector_(injector) {}

  void step(ScriptedRun& run, sitl_app::FlightOperator& op, sitl_app::ActiveReference& reference,
            sitl_app::ReplanScript& replans, sitl::SitlVehicle& vehicle);

 private:
  int take_mpc(ScriptedRun& run, const sitl_app::FlightOperator& op);
  void track(ScriptedRun& run, const sitl_app::FlightOperator& op,
             sitl_app::ActiveReference& reference, sitl_app::ReplanScript& replans,
             sitl::SitlVehicle& vehicle);
  void inject_faults(ScriptedRun& run, sitl_app::FlightOperator& op, sitl::SitlVehicle& vehicle,
                     int mpc_failed_now);

  const Options& o_;
  const Setup& s_;
  sitl_app::FaultInjector& injector_;
  bus::Subscription<msg::MpcTiming> timing_sub_{0};
  bus::Subscription<msg::MpcStatus> mpc_status_sub_{0};
  bus::Subscription<msg::VehicleState> state_sub_{0};
  bus::Subscription<msg::CommanderStatus> status_sub_{0};
  bus::Subscription<msg::EstimatorStatus> estimator_status_sub_{0};
  bus::Subscription<msg::MpcCommand> mpc_command_sub_{0};
  bus::Subscription<msg::WindEstimate> wind_sub_{0};
};

int FirmwareObserver::take_mpc(ScriptedRun& run, const sitl_app::FlightOperator& op) {
  msg::MpcTiming mt{};
  while (timing_sub_.update(&mt)) run.metrics.add_mpc_timing(static_cast<double>(mt.total_us));
  msg::MpcStatus ms{};
  int mpc_failed_now = 0;
  while (mpc_status_sub_.update(&ms)) {
    if (op.in_mission()) run.metrics.add_mpc_status(ms.status);
    if (ms.status == msg::MpcStatus::STATUS_FAILED) ++mpc_failed_now;
  }
  return mpc_failed_now;
}

void FirmwareObserver::track(ScriptedRun& run, const sitl_app::FlightOperator& op,
                             sitl_app::ActiveReference& reference, sitl_app::ReplanScript& replans,
                             sitl::SitlVehicle& vehicle) {
  const sitl::PlantState& ps = vehicle.plant().state();
  const sitl::PlantOutputs& po = vehicle.outputs();
  const uint64_t t_us = run.t_us;
  if (op.in_mission() && t_us >= op.mission_start_us() &&
      (t_us - (o_.realtime ? run.t_start_us : op.mission_start_us())) % 10000 == 0) {
    const double tt = static_cast<double>(t_us - op.mission_start_us()) * 1e-6;
    Eigen::Vector3d p_ref;
    if (reference.position_at(t_us, &p_ref)) {
      run.metrics.add_tracking(tt, ps.position_ned_m, p_ref, po.air.beta_rad, po.air.alpha_rad,
                               po.air.airspeed_mps, ps.velocity_ned_mps.norm());
      replans.add_tracking(t_us, (ps.position_ned_m - p_ref).norm());
      msg::WindEstimate we{};
      if (wind_sub_.copy(&we)) {
        run.metrics.add_wind_estimate(tt, msg::to_eigen(we.wind_ned_mps), we.valid, s_.wind_ned,
                                      ps.velocity_ned_mps);
      }
    }
  }
  msg::VehicleState vs{};
  if (airborne_phase(op) && t_us % 10000 == 0 && state_sub_.copy(&vs)) {
    run.metrics.add_estimator(msg::to_eigen(vs.position_m), ps.position_ned_m,
                              msg::to_eigen(vs.velocity_mps), ps.velocity_ned_mps,
                              Eigen::Quaterniond(vs.q[0], vs.q[1], vs.q[2], vs.q[3]).normalized(),
                              ps.attitude_b_to_ned);
  }
}

void FirmwareObserver::inject_faults(ScriptedRun& run, sitl_app::FlightOperator& op,
                                     sitl::SitlVehicle& vehicle, int mpc_failed_now) {
  if (injector_.empty() || op.mission_start_us() == 0 || run.t_us < op.mission_start_us()) return;
  const sitl::PlantState& ps = vehicle.plant().state();
  sitl_app::FaultObservation fo;
  fo.mission_s = static_cast<double>(run.t_us - op.mission_start_us()) * 1e-6;
  fo.have_estimate = state_sub_.copy(&fo.estimate);
  status_sub_.copy(&fo.status);
  fo.true_position_m = ps.position_ned_m;
  fo.true_velocity_mps = ps.velocity_ned_mps;
  fo.true_attitude = ps.attitude_b_to_ned;
  fo.have_estimator = estimator_status_sub_.copy(&fo.estimator);
  fo.new_mpc_failed_statuses = mpc_failed_now;
  msg::MpcCommand mc{};
  if (mpc_command_sub_.copy(&mc))
    fo.mpc_command_age_s = static_cast<double>(run.t_us - mc.timestamp) * 1e-6;
  injector_.step(fo, &vehicle, &op);
}

void FirmwareObserver::step(ScriptedRun& run, sitl_app::FlightOperator& op,
                            sitl_app::ActiveReference& reference, sitl_app::ReplanScript& replans,
                            sitl::SitlVehicle& vehicle) {
  const int mpc_failed_now = take_mpc(run, op);
  if (const char* crash =
          sitl_app::crash_reason(vehicle.plant().state(), vehicle.outputs(), airborne_phase(op))) {
    run.metrics.mark_crash(crash);
  }
  track(run, op, reference, replans, vehicle);
  inject_faults(run, op, vehicle, mpc_failed_now);
}

// ---- fly: arm, take off, hover, the trajectory, hover, land, disarm.
void fly_scripted(const Options& o, const Flight& f, FirmwareObserver& observer,
                  sitl_app::FlightOperator& op, sitl_app::ReplanScript& replans,
                  sitl::SitlVehicle& vehicle, ScriptedRun& run) {
  run.metrics.set_phases(f.phase_times, f.traj.total_duration_s());
  sitl_app::ActiveReference reference;
  auto& mgr = wq::WorkQueueManager::instance();
  const uint64_t dt_us = vehicle.step_us();
  // Real-time: the plant's time is the stack's clock, started on a 10 ms grid so the 100 Hz
  // metric samples fall on plant steps (the mission's start, stamped by the commander's
  // thread, is not on that grid: tracking is sampled on the plant's grid instead).
  run.t_start_us = o.realtime ? (time::now_us() / 10000 + 2) * 10000 : 0;
  // Each replan may restart a mission as long as the first.
  const double replan_allowance_s =
      replans.enabled() ? o.replan_count * (o.replan_every_s + f.traj.total_duration_s() + 30.0)
                        : 0.0;
  const uint64_t max_us =
      run.t_start_us +
      static_cast<uint64_t>((f.traj.total_duration_s() + 150.0 + replan_allowance_s) * 1e6);
  if (o.realtime) {
    mgr.start_threads(work_queue_status::thread_options_from_params(true));
    raise_simulator_priority();
  }
  const bool tty = !o.quiet && isatty(STDERR_FILENO);
  const auto wall0 = std::chrono::steady_clock::now();
  uint64_t next_progress_us = 0;
  for (run.t_us = run.t_start_us; run.t_us <= max_us && !op.finished() && !run.metrics.crashed();
       run.t_us += dt_us) {
    uint64_t wake_us = 0;
    if (o.realtime) {
      time::sleep_until_us(run.t_us);  // the firmware threads run meanwhile
      // How late the simulator (the sensor "driver", highest priority) wakes for each step.
      // The stack's jitter cannot be smaller: it is the OS's share of the figures.
      wake_us = time::now_us();
      run.sim_wake_late.add(time::age_us(run.t_us, wake_us));
      vehicle.publish_sensors(run.t_us);
    } else {
      vehicle.publish_sensors(run.t_us);
      mgr.advance_to(run.t_us);
    }
    vehicle.apply_actuators(run.t_us);
    run.invariants.step(run.t_us, wake_us);
    op.step(run.t_us);
    reference.update();
    replans.step(run.t_us, op.mission_start_us(), reference);
    observer.step(run, op, reference, replans, vehicle);
    if (!vehicle.step()) {
      run.metrics.mark_crash(std::string("plant integration failed: ") + vehicle.plant().error());
    }
    if (tty && run.t_us >= next_progress_us) {
      const sitl::PlantState& ps = vehicle.plant().state();
      next_progress_us = run.t_us + 250000;
      std::fprintf(stderr, "\r  t %6.1f s  %-8s  speed %5.1f m/s  alt %5.1f m  err %5.2f m   ",
                   static_cast<double>(run.t_us - run.t_start_us) * 1e-6,
                   sitl_app::to_string(op.phase()), ps.velocity_ned_mps.norm(),
                   -ps.position_ned_m.z(), op.in_mission() ? run.metrics.last_error_m() : 0.0);
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (o.realtime) mgr.stop_threads();
  stop_firmware();
}

// ---- report
nlohmann::json report_json(const Options& o, const Setup& s, const Flight& f,
                           const sitl_app::FlightOperator& op,
                           const sitl_app::ReplanScript& replans,
                           const sitl_app::FaultInjector& injector, sitl::SitlVehicle& vehicle,
                           const ScriptedRun& run, bool flight_safe, bool ok) {
  nlohmann::json j = run.metrics.to_json();
  if (!ok && !run.metrics.crashed() && !op.failure().empty()) j["failure"] = op.failure();
  j["scenario"] = f.scenario.name;
  j["speed_mps"] = o.speed_mps;
  j["airframe"] = o.airframe;
  if (!o.airframe_file.empty()) j["airframe_file"] = o.airframe_file;
  j["estimator"]["source"] = o.estimator;
  j["controller"] = o.controller;
  j["seed"] = o.seed;
  j["wind_mps"] = {s.wind_ned.x(), s.wind_ned.y(), s.wind_ned.z()};
  j["turbulence"] = o.turbulence;
  j["turbulence_w20_mps"] = s.turbulence_w20_mps;
  j["trajectory_s"] = f.traj.total_duration_s();
  // Mission time flown against the active reference (tracking samples every 10 ms): longer
  // than trajectory_s when a replan extended the mission.
  j["tracking_s"] = static_cast<double>(run.metrics.whole().n) * 0.01;
  j["deadline_misses"] = {{"rate_ctrl", deadline_misses(wq::QueueId::kRateCtrl)},
                          {"estimator", deadline_misses(wq::QueueId::kEstimator)},
                          {"mpc", deadline_misses(wq::QueueId::kMpc)},
                          {"lp_default", deadline_misses(wq::QueueId::kLpDefault)},
                          {"logger", deadline_misses(wq::QueueId::kLogger)},
                          {"lp_planner", deadline_misses(wq::QueueId::kPlanner)}};
  j["dshot"] = {{"frames", vehicle.stats().dshot_frames},
                {"bad_crc", vehicle.stats().dshot_bad_crc}};
  const double sim_s = static_cast<double>(run.t_us - run.t_start_us) * 1e-6;
  j["sim_s"] = sim_s;
  j["wall_s"] = run.wall_s;
  j["realtime_factor"] = run.wall_s > 0 ? sim_s / run.wall_s : 0.0;
  if (o.realtime) {
    j["work_queues"] = work_queue_status::status_json();
    j["simulator_wake_late_us"] = {{"p50", run.sim_wake_late.quantile_us(0.5)},
                                   {"p99", run.sim_wake_late.quantile_us(0.99)},
                                   {"max", run.sim_wake_late.max_us()}};
  }
  j["plan_ms"] = f.plan_ms;
  if (replans.enabled()) j["replans"] = replans.to_json();
  j["invariants"] = run.invariants.to_json();
  if (!injector.empty()) {
    j["faults"] = injector.to_json(flight_safe);
    j["faults_as_expected"] = injector.all_as_expected(flight_safe);
    j["landed_and_disarmed"] = op.landed_and_disarmed();
  }
  return j;
}

void print_tracking(const Options& o, const nlohmann::json& j) {
  std::printf("\napflight-sitl: %s at %.1f m/s on %s (%s estimator, seed %llu)\n",
              j["scenario"].get<std::string>().c_str(), o.speed_mps, o.airframe.c_str(),
              o.estimator.c_str(), static_cast<unsigned long long>(o.seed));
  std::printf("  %-22s %10s %10s\n", "phase", "RMSE [m]", "MaxAE [m]");
  std::printf("  %-22s %10.3f %10.3f\n", "whole trajectory", j["rmse_m"].get<double>(),
              j["maxae_m"].get<double>());
  for (const char* p : {"forward_transition", "level", "backward_transition"}) {
    std::printf("  %-22s %10.3f %10.3f\n", p, j["phases"][p]["rmse_m"].get<double>(),
                j["phases"][p]["maxae_m"].get<double>());
  }
  std::printf("  max sideslip (level) %.2f deg, peak speed %.2f m/s\n",
              j["max_sideslip_deg"].get<double>(), j["peak_speed_mps"].get<double>());
  const auto& alpha = j["phases"]["level"]["alpha_deg"];
  std::printf("  angle of attack (level) %.1f +- %.1f deg (%.1f .. %.1f)\n",
              alpha["mean"].get<double>(), alpha["std"].get<double>(), alpha["min"].get<double>(),
              alpha["max"].get<double>());
  const auto& we = j["wind_estimate"];
  std::printf("  wind estimate: RMS error %.2f m/s (%s), valid at %.1f s, converged at %.1f s\n",
              we["rms_error_mps"].get<double>(),
              we["after_full_turn"].get<bool>() ? "after the first full turn" : "level flight",
              we["valid_s"].get<double>(), we["converged_s"].get<double>());
}

void print_report(const Options& o, const nlohmann::json& j, const ScriptedRun& run,
                  const sitl_app::FlightOperator& op, const sitl_app::ReplanScript& replans,
                  const sitl_app::FaultInjector& injector) {
  print_tracking(o, j);
  std::printf("  MPC solve: median %.0f us, p99 %.0f us, max %.0f us; failures %ld\n",
              j["mpc_solve_us"]["median"].get<double>(), j["mpc_solve_us"]["p99"].get<double>(),
              j["mpc_solve_us"]["max"].get<double>(), j["mpc_failures"].get<long>());
  std::printf("  estimator error RMS: pos %.3f m, vel %.3f m/s, att %.2f deg\n",
              j["estimator"]["pos_rms_m"].get<double>(),
              j["estimator"]["vel_rms_mps"].get<double>(),
              j["estimator"]["att_rms_deg"].get<double>());
  std::printf("  sim %.1f s in %.1f s wall (%.0fx real time)\n", j["sim_s"].get<double>(),
              run.wall_s, j["realtime_factor"].get<double>());
  if (o.realtime) {
    static char status[8192];
    wq::WorkQueueManager::instance().format_status(status, sizeof(status));
    std::printf("  simulator (sensor) wake-up late: p50 %.0f us, p99 %.0f us, max %.0f us\n",
                run.sim_wake_late.quantile_us(0.5), run.sim_wake_late.quantile_us(0.99),
                static_cast<double>(run.sim_wake_late.max_us()));
    std::printf("  work queues (real-time mode):\n%s", status);
  }
  replans.print(stdout);
  if (run.metrics.crashed()) std::printf("  CRASHED: %s\n", run.metrics.crash_reason().c_str());
  if (!op.failure().empty()) std::printf("  operator: %s\n", op.failure().c_str());
  if (!run.invariants.ok()) {
    std::printf("  INVARIANT VIOLATED:\n");
    for (const auto& v : j["invariants"]["first_violations"])
      std::printf("    %s\n", v.get<std::string>().c_str());
  }
  if (injector.empty()) return;
  for (const auto& f : j["faults"]) {
    std::printf("  fault %s@%g:%g: expected %s, observed %s -> %s\n",
                f["kind"].get<std::string>().c_str(), f["at_s"].get<double>(),
                f["arg"].get<double>(), f["expected"].get<std::string>().c_str(),
                f["observed"].get<std::string>().c_str(),
                f["as_expected"].get<bool>() ? "as expected" : "NOT AS EXPECTED");
  }
}

// The figures (flight_plots.hpp); a failure is a warning: the flight's verdict stands.
void make_plots(const Options& o) {
  std::string error;
  if (!sitl_app::make_flight_plots(o.out, &error))
    std::fprintf(stderr, "apflight-sitl: warning: plotting failed: %s\n", error.c_str());
}

// The scripted flight, its checks and its report. Returns the exit status.
int run_scripted(const Options& o, const Setup& s, const Flight& f, sitl::SitlVehicle& vehicle) {
  sitl_app::FaultInjector injector(s.faults);
  sitl_app::FlightOperator op(f.traj, -f.start.z());
  sitl_app::ReplanScript replans(f.replan_options);
  ScriptedRun run(vehicle::motor_curve().max_thrust_n, !o.realtime);
  FirmwareObserver observer(o, s, injector);
  fly_scripted(o, f, observer, op, replans, vehicle, run);
  if (!run.metrics.crashed() && !op.finished())
    run.metrics.mark_crash("flight did not finish in time");
  run.invariants.set_queue_deadline_misses(deadline_misses(wq::QueueId::kRateCtrl),
                                           deadline_misses(wq::QueueId::kEstimator));
  // With faults, failsafes that end the mission early are the expected outcome: the flight is
  // good if it ended on the ground, disarmed, and every fault was handled as expected.
  const bool flight_safe = !run.metrics.crashed() && op.landed_and_disarmed();
  const bool ok =
      run.invariants.ok() &&
      (injector.empty() ? !run.metrics.crashed() && op.phase() == sitl_app::OperatorPhase::kDone
                        : flight_safe && injector.all_as_expected(flight_safe));
  const nlohmann::json j =
      report_json(o, s, f, op, replans, injector, vehicle, run, flight_safe, ok);
  {
    std::ofstream out(o.out + "/metrics.json");
    out << j.dump(2) << "\n";
  }
  print_report(o, j, run, op, replans, injector);
  if (o.plots) make_plots(o);
  std::printf("  results in %s\n", o.out.c_str());
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"apflight SITL: fly the whole stack against the simulated tail-sitter"};
  app.footer("Exit status: 0 flown, 1 crashed or failed, 2 bad input.");
  apflight::cli::show_defaults(app);
  add_flight_options(app, o);
  add_link_options(app, o);
  if (const int rc = apflight::cli::parse(app, argc, argv); rc != apflight::cli::kNotDone)
    return rc;
  Setup s;
  if (const int rc = apply_options(o, &s); rc != 0) return rc;
  Flight f;
  if (const int rc = prepare_flight(o, &f); rc != 0) return rc;
  std::string err;
  sitl::SitlVehicle vehicle;
  if (!vehicle.init(vehicle_config(o, s, f), &err)) return fail_input(err);
  if (!o.hitl.empty()) return run_hitl_flight(o, f, vehicle);
  // The prior-based baselines may know the true airframe: the plant's own model file.
  const std::string airframe_model_file =
      !o.airframe_file.empty()
          ? o.airframe_file
          : (aero::default_airframe_dir() / aero::airframe_file_name(o.airframe)).string();
  if (const int rc = start_firmware(o, airframe_model_file); rc != 0) return rc;
  if (o.offboard) {
    o.offboard_options.out = o.out;
    o.offboard_options.quiet = o.quiet;
    const int rc = sitl_app::run_offboard(o.offboard_options, vehicle);
    stop_firmware();
    return rc;
  }
  return run_scripted(o, s, f, vehicle);
}
