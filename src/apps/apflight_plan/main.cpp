// SPDX-License-Identifier: BSD-3-Clause
// apflight-plan: plans a scenario's trajectory and writes it (apflight-trajectory JSON) plus
// plan_metrics.json beside it. With the scenario's wind_ned_mps the tangential acceleration,
// body rates and alpha in the metrics are air-frame values; peak_speed_mps is the ground speed.
//   apflight-plan --scenario circle --speed 12 [--radius R] [--scenario-dir DIR] --out traj.json
// A refused plan (route checks, bounds violated by more than 3 %, time budget) prints the reason;
// exit 2 for a route that fails its checks, 3 for one the optimiser cannot fly.
#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include "cli/cli_parse.hpp"

#include "planner/planner.hpp"
#include "planner/route.hpp"
#include "planner/scenario.hpp"
#include "trajectory/trajectory_json.hpp"

namespace {

using apflight::planner::ConstraintViolation;
using nlohmann::json;

json violation_json(const ConstraintViolation& v) {
  return {{"abs", v.abs}, {"frac", v.frac}};
}

json planner_params_json(const apflight::planner::Scenario& s) {
  const auto& c = s.planner;
  return {
      {"scenario", s.name},
      {"path_type", apflight::planner::to_string(s.path.type)},
      {"radius_m", s.path.radius_m},
      {"start_ned_m", {s.start_ned_m.x(), s.start_ned_m.y(), s.start_ned_m.z()}},
      {"v_max_mps", c.v_max_mps},
      {"wind_ned_mps", {c.wind_ned_mps.x(), c.wind_ned_mps.y(), c.wind_ned_mps.z()}},
      {"a_max_mps2", c.a_max_mps2},
      {"a_min_mps2", c.a_min_mps2},
      {"omega_max_radps", {c.omega_max_radps.x(), c.omega_max_radps.y(), c.omega_max_radps.z()}},
      {"time_weight", c.time_weight},
      {"samples_per_piece", c.samples_per_piece},
      {"weight_speed", c.weight_speed},
      {"weight_tangential_acc", c.weight_tangential_acc},
      {"weight_omega", c.weight_omega},
      {"constraint_margin", c.constraint_margin},
      {"phi",
       {{"phi11", c.flatness.phi.phi11},
        {"phi13", c.flatness.phi.phi13},
        {"phi31", c.flatness.phi.phi31},
        {"phi33", c.flatness.phi.phi33}}}};
}

int run(int argc, char** argv) {
  CLI::App app{"apflight-plan: aerodynamic-prior-free tail-sitter trajectory planner"};
  app.footer(
      "Exit status: 0 planned, 2 bad input or a route that fails its checks, 3 a route the "
      "optimiser cannot fly, 4 the output cannot be written, 1 any other error.");
  apflight::cli::show_defaults(app);
  std::string scenario_name, out_path;
  std::string scenario_dir = std::string(APFLIGHT_SOURCE_DIR) + "/sitl/scenarios";
  double speed = std::numeric_limits<double>::quiet_NaN(),
         radius = std::numeric_limits<double>::quiet_NaN();
  app.add_option("--scenario", scenario_name,
                 "scenario name (file in --scenario-dir) or .yaml path")
      ->required();
  app.add_option("--speed", speed, "cruise speed override, m/s");
  app.add_option("--radius", radius, "radius override, m (circle, figure8)");
  app.add_option("--scenario-dir", scenario_dir, "directory of scenario YAML files");
  app.add_option("--out", out_path, "output trajectory JSON")->required();
  if (const int rc = apflight::cli::parse(app, argc, argv); rc != apflight::cli::kNotDone)
    return rc;

  apflight::planner::ScenarioOverrides ov;
  if (app.count("--speed")) ov.speed_mps = speed;
  if (app.count("--radius")) ov.radius_m = radius;
  const auto loaded = apflight::planner::load_scenario_file(
      apflight::planner::scenario_path(scenario_dir, scenario_name), ov);
  if (!loaded.ok) {
    std::cerr << "apflight-plan: " << loaded.error << '\n';
    return 2;
  }
  const auto& sc = loaded.scenario;
  const auto res = apflight::planner::plan_scenario(sc);
  if (!res.ok) {
    // A route that fails its checks is bad input (2); one the optimiser cannot fly, 3.
    using apflight::planner::Refusal;
    const bool optimiser = res.refusal == Refusal::kConstraintViolation ||
                           res.refusal == Refusal::kTimeBudget ||
                           res.refusal == Refusal::kNotConverged;
    std::cerr << "apflight-plan: " << sc.name << ": refused ("
              << apflight::planner::to_string(res.refusal) << "): " << res.error << '\n';
    return optimiser ? 3 : 2;
  }
  std::string err;
  // The output's folder is made if it does not exist, as apflight-sitl does with --out.
  const std::filesystem::path out_dir = std::filesystem::path(out_path).parent_path();
  std::error_code ec;
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "apflight-plan: cannot create " << out_dir.string() << ": " << ec.message()
              << '\n';
    return 4;
  }
  if (!apflight::trajectory::write_trajectory_file(out_path, res.trajectory,
                                                   planner_params_json(sc), &err)) {
    std::cerr << "apflight-plan: " << err << '\n';
    return 4;
  }
  const auto& m = res.metrics;
  const json metrics = {
      {"scenario", sc.name},
      {"speed_mps", sc.speed_mps},
      {"radius_m", sc.path.radius_m},
      {"status", apflight::lbfgs::to_string(res.status)},
      {"plan_ms", res.plan_ms},
      {"check_ms", res.check_ms},
      {"iterations", res.iterations},
      {"evaluations", res.evaluations},
      {"cost", res.cost},
      {"num_pieces", res.trajectory.num_pieces()},
      {"total_time_s", m.total_time_s},
      {"wind_ned_mps",
       {sc.planner.wind_ned_mps.x(), sc.planner.wind_ned_mps.y(), sc.planner.wind_ned_mps.z()}},
      {"peak_speed_mps", m.peak_speed_mps},
      {"peak_airspeed_mps", m.peak_airspeed_mps},
      {"forward_transition_s", m.forward_transition_s},
      {"backward_transition_s", m.backward_transition_s},
      {"peak_tangential_acc_mps2", m.peak_tangential_acc_mps2},
      {"min_tangential_acc_mps2", m.min_tangential_acc_mps2},
      {"peak_abs_omega_radps",
       {m.peak_abs_omega_radps.x(), m.peak_abs_omega_radps.y(), m.peak_abs_omega_radps.z()}},
      {"min_alpha_deg", m.min_alpha_rad * 180.0 / M_PI},
      {"check_rate_hz", 1000},
      {"check_samples", m.num_samples},
      {"violation",
       {{"speed", violation_json(m.speed)},
        {"tangential_acc", violation_json(m.tangential_acc)},
        {"omega_x", violation_json(m.omega_x)},
        {"omega_y", violation_json(m.omega_y)},
        {"omega_z", violation_json(m.omega_z)}}},
      {"max_violation_frac", m.max_violation_frac}};
  const auto metrics_path =
      (std::filesystem::path(out_path).parent_path() / "plan_metrics.json").string();
  std::ofstream f(metrics_path);
  f << metrics.dump(2) << '\n';
  if (!f) {
    std::cerr << "apflight-plan: cannot write " << metrics_path << '\n';
    return 4;
  }
  std::cout << metrics.dump(2) << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "apflight-plan: " << e.what() << '\n';
    return 1;
  }
}
