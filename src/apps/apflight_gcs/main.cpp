// SPDX-License-Identifier: BSD-3-Clause
// apflight-gcs: the ground station of the DDS offboard link.
//
//   apflight-gcs watch                      live telemetry page (a few times a second)
//   apflight-gcs arm | takeoff [--height H] | land | hold | start
//   apflight-gcs upload traj.json           upload a trajectory (trajectory_json format)
//   apflight-gcs mission upload FILE.yaml   the vehicle plans the scenario (in flight: replans)
//   apflight-gcs goto N E D | return        replan to a point / back to the first mission's start
//   apflight-gcs record FILE                every received sample as JSON lines
//   apflight-gcs plan-and-fly --scenario circle --speed 12   plan on the ground, fly it
//   apflight-gcs list                       vehicles on the domain
//   apflight-gcs param get NAME | set NAME VALUE | list   parameters at run time
// Exit status: 0 accepted / done, 1 refused or failed, 2 bad input, 3 no vehicle.
#include <CLI/CLI.hpp>

#include "cli/cli_parse.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "apflight_gcs/fly.hpp"
#include "apflight_gcs/gcs_link.hpp"
#include "apflight_gcs/param_cli.hpp"
#include "apflight_gcs/telemetry_view.hpp"
#include "planner/planner.hpp"
#include "planner/route.hpp"
#include "planner/scenario.hpp"
#include "trajectory/trajectory_json.hpp"
#include "trajectory_msg/mission_text.hpp"
#include "trajectory_msg/trajectory_msg.hpp"

#ifndef APFLIGHT_SOURCE_DIR
#define APFLIGHT_SOURCE_DIR "."
#endif

using namespace apflight;

namespace {
bool g_stop = false;
void on_signal(int) {
  g_stop = true;
}

int bad_input(const std::string& what) {
  std::fprintf(stderr, "apflight-gcs: %s\n", what.c_str());
  return 2;
}

int send_one(gcs::GcsLink& link, uint16_t command, double param0, const char* what,
             double timeout_s) {
  const uint32_t seq = link.send_command(command, param0);
  std::string text;
  if (seq == 0) {
    std::printf("%s: DDS write failed\n", what);
    return 1;
  }
  const bool ok = link.wait_answer(seq, timeout_s, &text);
  std::printf("%s: %s (%s)\n", what, ok ? "accepted" : "REFUSED", text.c_str());
  return ok ? 0 : 1;
}

int upload(gcs::GcsLink& link, const trajectory::PolyTrajectory& t, double timeout_s) {
  msg::Trajectory m{};
  const uint32_t id = static_cast<uint32_t>(gcs::monotonic_us() & 0x7fffffffu) | 1u;
  if (!trajectory_msg::to_message(t, id, gcs::monotonic_us(), &m))
    return bad_input("trajectory has no pieces or more than 64");
  link.poll();
  const uint64_t rejected_before = link.bridge.last_rejected_us;
  if (!link.send_trajectory(m)) {
    std::printf("upload: DDS write failed\n");
    return 1;
  }
  const uint64_t until = gcs::monotonic_us() + static_cast<uint64_t>(timeout_s * 1e6);
  while (gcs::monotonic_us() < until) {
    link.poll();
    if (link.active_trajectory.trajectory_id == id) {
      std::printf("upload: accepted (trajectory %u, %d pieces, %.1f s)\n", id, m.piece_count,
                  t.total_duration_s());
      return 0;
    }
    if (link.bridge.last_rejected_us != rejected_before &&
        link.bridge.last_rejected_topic == msg::DdsBridgeStatus::TOPIC_TRAJECTORY) {
      std::printf("upload: REFUSED (%s)\n", link.bridge.last_reason_text);
      return 1;
    }
    link.heartbeat();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("upload: no answer within %.1f s\n", timeout_s);
  return 1;
}

// Sends a mission_request and prints the planner's answer (mission_ack) or the bridge's
// rejection.
int send_mission(gcs::GcsLink& link, uint8_t kind, const std::string& yaml,
                 const double (&target)[3], const char* what, double timeout_s) {
  const uint32_t seq = link.send_mission_request(kind, yaml, target);
  if (seq == 0) {
    std::printf("%s: DDS write failed\n", what);
    return 1;
  }
  std::string text;
  const bool ok = link.wait_answer(seq, timeout_s, &text);
  std::printf("%s: %s (%s)\n", what, ok ? "accepted" : "REFUSED", text.c_str());
  return ok ? 0 : 1;
}

// Everything the command line sets.
struct GcsOptions {
  int domain = 0;
  std::string vehicle;
  std::string dds_config;
  double timeout_s = 10.0;
  double duration_s = 0.0;
  double refresh_hz = 4.0;
  bool force_disarm = false;
  double height_m = 0.0;
  std::string traj_file;
  std::string mission_file;
  std::vector<double> goto_ned;
  std::string record_file;
  std::string scenario = "circle";
  std::string scenario_dir = std::string(APFLIGHT_SOURCE_DIR) + "/sitl/scenarios";
  double speed_mps = 12.0;
  double radius_m = 0.0;
  std::string summary_file;
  gcs::FlyOptions fly_opts;
  gcs::ParamCli param_cli;
};

void add_link_and_command_options(CLI::App& app, GcsOptions* o) {
  app.add_option("--domain", o->domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--vehicle", o->vehicle, "vehicle namespace (e.g. vehicle1); default: discover");
  app.add_option("--dds-config", o->dds_config,
                 "Cyclone DDS configuration file (sets CYCLONEDDS_URI)");
  app.add_option("--timeout", o->timeout_s, "seconds to wait for a vehicle or an answer");
  auto* watch = app.add_subcommand("watch", "print live telemetry");
  watch->add_option("--duration", o->duration_s, "seconds (0: until Ctrl-C)");
  watch->add_option("--rate", o->refresh_hz, "refreshes per second")->check(CLI::Range(0.5, 20.0));
  app.add_subcommand("list", "list the vehicles on the domain");
  app.add_subcommand("arm", "arm");
  app.add_subcommand("disarm", "disarm (refused in flight unless --force)")
      ->add_flag("--force", o->force_disarm,
                 "disarm even in flight: the kill switch, the motors stop at once");
  app.add_subcommand("takeoff", "take off")
      ->add_option("--height", o->height_m, "height above the take-off point [m] (0: default)");
  app.add_subcommand("land", "land");
  app.add_subcommand("hold", "hold position");
  app.add_subcommand("start", "start the mission (fly the uploaded trajectory)");
  app.add_subcommand("upload", "upload a trajectory JSON file")
      ->add_option("file", o->traj_file, "trajectory JSON")
      ->required();
  auto* rec = app.add_subcommand("record", "record telemetry as JSON lines");
  rec->add_option("file", o->record_file, "output file")->required();
  rec->add_option("--duration", o->duration_s, "seconds (0: until Ctrl-C)");
  gcs::add_param_subcommand(app, &o->param_cli);
}

void add_planning_options(CLI::App& app, GcsOptions* o) {
  auto* mission = app.add_subcommand("mission", "onboard planning");
  mission->require_subcommand(1);
  mission
      ->add_subcommand("upload",
                       "upload a scenario YAML: the vehicle plans it (in flight: replans)")
      ->add_option("file", o->mission_file, "scenario YAML (sitl/scenarios format)")
      ->required();
  app.add_subcommand("goto", "replan to a point (NED, m) and hold there")
      ->add_option("ned", o->goto_ned, "N E D [m]")
      ->expected(3)
      ->required();
  app.add_subcommand("return", "replan back to the start point of the flight's first mission");
  auto* paf =
      app.add_subcommand("plan-and-fly", "plan a scenario on the ground, upload it and fly it");
  paf->add_option("--scenario", o->scenario, "scenario name or YAML path");
  paf->add_option("--scenario-dir", o->scenario_dir, "directory of scenario files");
  paf->add_option("--speed", o->speed_mps, "cruise speed [m/s]")->check(CLI::Range(0.5, 40.0));
  paf->add_option("--radius", o->radius_m, "radius [m] (0: scenario's)");
  paf->add_option("--trajectory", o->traj_file, "fly this trajectory JSON instead of planning");
  paf->add_option("--summary", o->summary_file, "write the flight summary JSON here");
  paf->add_option("--max-wall", o->fly_opts.max_wall_s, "give up after this many seconds");
}

// The inputs read before joining the domain (planning errors are input errors): the
// trajectory of upload / plan-and-fly, the text of a mission upload. 0, or the exit status.
int read_inputs(const GcsOptions& o, const std::string& cmd, trajectory::PolyTrajectory* traj,
                std::string* mission_yaml) {
  if (cmd == "mission") {
    std::string err;
    if (!trajectory_msg::read_mission_text(o.mission_file, mission_yaml, &err))
      return bad_input(err);
  }
  if (cmd == "upload" || (cmd == "plan-and-fly" && !o.traj_file.empty())) {
    const auto r = trajectory::read_trajectory_file(o.traj_file);
    if (!r.ok) return bad_input(r.error);
    *traj = r.file.trajectory;
  } else if (cmd == "plan-and-fly") {
    planner::ScenarioOverrides ov;
    ov.speed_mps = o.speed_mps;
    if (o.radius_m > 0.0) ov.radius_m = o.radius_m;
    const auto sc =
        planner::load_scenario_file(planner::scenario_path(o.scenario_dir, o.scenario), ov);
    if (!sc.ok) return bad_input(sc.error);
    const planner::PlanResult pr = planner::plan_scenario(sc.scenario);
    if (!pr.ok)
      return bad_input(std::string("plan refused (") + planner::to_string(pr.refusal) +
                       "): " + pr.error);
    *traj = pr.trajectory;
    std::printf("apflight-gcs: planned %s at %.1f m/s: %d pieces, %.1f s, %.1f ms\n",
                sc.scenario.name.c_str(), o.speed_mps, traj->num_pieces(), traj->total_duration_s(),
                pr.plan_ms);
  }
  return 0;
}

int fly_and_report(gcs::GcsLink& link, const trajectory::PolyTrajectory& traj,
                   const GcsOptions& o) {
  const nlohmann::json summary = gcs::fly(link, traj, o.fly_opts);
  if (!o.summary_file.empty()) std::ofstream(o.summary_file) << summary.dump(2) << "\n";
  std::printf(
      "apflight-gcs: flight %s%s; vehicle_state %.1f Hz (max gap %.1f ms); tracking RMSE "
      "%.3f m, MaxAE %.3f m (from telemetry)\n",
      summary["ok"].get<bool>() ? "done" : "FAILED: ",
      summary.value("failure", std::string()).c_str(),
      summary["vehicle_state"]["rate_hz"].get<double>(),
      summary["vehicle_state"]["max_gap_ms"].get<double>(),
      summary["tracking"]["rmse_m"].get<double>(), summary["tracking"]["maxae_m"].get<double>());
  return summary["ok"].get<bool>() ? 0 : 1;
}

// The command on an open link. Returns the exit status.
int run_command(gcs::GcsLink& link, const std::string& cmd, const GcsOptions& o,
                const trajectory::PolyTrajectory& traj, const std::string& mission_yaml) {
  using msg::VehicleCommand;
  const double timeout_s = o.timeout_s;
  if (cmd == "watch") return gcs::watch(link, o.duration_s, o.refresh_hz, g_stop);
  if (cmd == "record") return gcs::record(link, o.record_file, o.duration_s, g_stop);
  if (cmd == "arm") return send_one(link, VehicleCommand::CMD_ARM, 0.0, "arm", timeout_s);
  if (cmd == "disarm") {
    return send_one(link, VehicleCommand::CMD_DISARM, o.force_disarm ? 1.0 : 0.0, "disarm",
                    timeout_s);
  }
  if (cmd == "takeoff")
    return send_one(link, VehicleCommand::CMD_TAKEOFF, o.height_m, "takeoff", timeout_s);
  if (cmd == "land") return send_one(link, VehicleCommand::CMD_LAND, 0.0, "land", timeout_s);
  if (cmd == "hold") return send_one(link, VehicleCommand::CMD_HOLD, 0.0, "hold", timeout_s);
  if (cmd == "start")
    return send_one(link, VehicleCommand::CMD_MISSION_START, 0.0, "start", timeout_s);
  if (cmd == "upload") return upload(link, traj, timeout_s);
  if (cmd == "param") return gcs::run_param(link, o.param_cli, timeout_s);
  const double no_target[3] = {0.0, 0.0, 0.0};
  if (cmd == "mission") {
    return send_mission(link, msg::MissionRequest::KIND_MISSION, mission_yaml, no_target,
                        "mission upload", timeout_s);
  }
  if (cmd == "goto") {
    const double p[4] = {o.goto_ned[0], o.goto_ned[1], o.goto_ned[2], 0.0};
    const uint32_t seq = link.send_command_params(VehicleCommand::CMD_GOTO, p);
    std::string text;
    const bool ok = seq != 0 && link.wait_answer(seq, timeout_s, &text);
    std::printf("goto: %s (%s)\n", ok ? "accepted" : "REFUSED", text.c_str());
    return ok ? 0 : 1;
  }
  if (cmd == "return") {
    return send_mission(link, msg::MissionRequest::KIND_RETURN, "", no_target, "return", timeout_s);
  }
  return fly_and_report(link, traj, o);  // plan-and-fly
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"apflight ground station: telemetry and commands over DDS"};
  app.footer("Exit status: 0 accepted / done, 1 refused or failed, 2 bad input, 3 no vehicle.");
  apflight::cli::show_defaults(app);
  app.require_subcommand(1);
  GcsOptions o;
  add_link_and_command_options(app, &o);
  add_planning_options(app, &o);
  if (const int rc = apflight::cli::parse(app, argc, argv); rc != apflight::cli::kNotDone)
    return rc;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  dds::use_config_file(o.dds_config.c_str());
  const std::string cmd = app.get_subcommands().front()->get_name();
  trajectory::PolyTrajectory traj;
  std::string mission_yaml;
  if (const int rc = read_inputs(o, cmd, &traj, &mission_yaml); rc != 0) return rc;

  gcs::GcsLink link;
  std::string err;
  if (cmd == "list") {
    if (!link.open(o.domain, "vehicle0", 0.0, &err)) return bad_input(err);
    const auto found = link.discover(o.timeout_s);
    for (const std::string& v : found) std::printf("%s\n", v.c_str());
    return found.empty() ? 3 : 0;
  }
  if (!link.open(o.domain, o.vehicle, o.timeout_s, &err)) {
    std::fprintf(stderr, "apflight-gcs: %s\n", err.c_str());
    return 3;
  }
  // Let the reliable endpoints match before the first write (after the DDS Security handshake
  // when the domain is secured); telemetry alone needs no match.
  if (cmd != "watch" && cmd != "record" && !link.wait_command_matched(o.timeout_s)) {
    std::fprintf(stderr, "apflight-gcs: %s does not take commands from this participant\n",
                 link.vehicle().c_str());
    return 1;
  }
  link.poll();
  return run_command(link, cmd, o, traj, mission_yaml);
}
