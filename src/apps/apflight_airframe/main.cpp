// SPDX-License-Identifier: BSD-3-Clause
// apflight-airframe: the seeded tail-sitter family and airframe-file checks.
//
//   apflight-airframe generate --seed 1 --count 100 --out out/airframes
//   apflight-airframe check FILE
//
// generate writes DIR/af_<seed>_<index>.yaml (ma_bspline format with vehicle and sideslip
// sections, sitl/airframes/README.md) and DIR/family.json (the drawn parameters of each), and
// loads every file back through the airframe loader. check loads one file as apflight-sitl
// --airframe-file would and prints what it describes. Exit status: 0 done, 1 a generated file
// failed its own check, 2 bad input.
#include <CLI/CLI.hpp>

#include "cli/cli_parse.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "aero/airframe_loader.hpp"
#include "airframe_family/airframe_yaml.hpp"
#include "airframe_family/family.hpp"
#include "constants/constants.hpp"

namespace fs = std::filesystem;
using namespace apflight;

namespace {

constexpr double kHoverMarginThrustToWeight = 1.3;  // the family's promise: >= 30 % margin

nlohmann::json drawn_json(const airframe_family::DrawnAirframe& d, const std::string& file) {
  const auto& w = d.wing;
  const auto& v = d.vehicle;
  return {
      {"file", file},
      {"seed", d.seed},
      {"index", d.index},
      {"lift_slope_per_rad", w.lift_slope_per_rad},
      {"aspect_ratio", w.aspect_ratio},
      {"stall_angle_deg", w.stall_angle_rad * 180.0 / 3.141592653589793},
      {"stall_sharpness_per_rad", w.stall_sharpness_per_rad},
      {"zero_lift_angle_deg", w.zero_lift_angle_rad * 180.0 / 3.141592653589793},
      {"zero_lift_drag", w.zero_lift_drag},
      {"pitch_moment_fraction", d.pitch_moment_fraction},
      {"mass_kg", v.mass_kg},
      {"wing_area_m2", v.wing_area_m2},
      {"wing_span_m", v.wing_span_m},
      {"inertia_kgm2", v.inertia_kgm2},
      {"motor_max_thrust_n", v.motor_max_thrust_n},
      {"motor_quadratic_k", v.motor_quadratic_k},
      {"motor_time_constant_s", v.motor_time_constant_s},
      {"motor_arm_y_m", v.motor_arm_y_m},
      {"motor_arm_z_m", v.motor_arm_z_m},
      {"motor_torque_coefficient_m", v.motor_torque_coefficient_m},
      {"thrust_to_weight", aero::thrust_to_weight(v.mass_kg, v.motor_max_thrust_n, kGravity_mps2)}};
}

int generate(uint64_t seed, int count, const std::string& out) {
  std::string err;
  const auto lyu = aero::load_lyu_global(aero::default_airframe_dir() / "lyu_global.json", &err);
  if (!lyu) {
    std::fprintf(stderr, "apflight-airframe: the reference pitching moment: %s\n", err.c_str());
    return 2;
  }
  // lyu_global's pitching moment per V^2 at beta = 0 (10 m/s: above the 0.5 m/s threshold).
  const auto lyu_moment_per_v2 = [&](double alpha_rad) {
    const Eigen::Vector3d v = 10.0 * Eigen::Vector3d(std::cos(alpha_rad), 0.0, std::sin(alpha_rad));
    return lyu->wrench(v).moment_b_nm.y() / 100.0;
  };
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "apflight-airframe: cannot create %s: %s\n", out.c_str(),
                 ec.message().c_str());
    return 2;
  }
  nlohmann::json family = nlohmann::json::array();
  for (int i = 0; i < count; ++i) {
    const airframe_family::DrawnAirframe d = airframe_family::draw_airframe(seed, i);
    char name[64];
    std::snprintf(name, sizeof name, "af_%llu_%03d.yaml", static_cast<unsigned long long>(seed), i);
    const fs::path file = fs::path(out) / name;
    std::ofstream(file) << airframe_family::airframe_yaml(d, lyu_moment_per_v2);
    const auto loaded = aero::load_airframe_file(file, &err);
    if (!loaded || !loaded->vehicle) {
      std::fprintf(stderr, "apflight-airframe: generated %s does not load: %s\n", file.c_str(),
                   err.c_str());
      return 1;
    }
    const auto& v = *loaded->vehicle;
    if (aero::thrust_to_weight(v.mass_kg, v.motor_max_thrust_n, kGravity_mps2) <
        kHoverMarginThrustToWeight) {
      std::fprintf(stderr, "apflight-airframe: %s has less than 30 %% thrust margin\n",
                   file.c_str());
      return 1;
    }
    family.push_back(drawn_json(d, name));
  }
  std::ofstream(fs::path(out) / "family.json") << family.dump(1) << "\n";
  std::printf("apflight-airframe: %d airframes of seed %llu in %s (family.json lists them)\n",
              count, static_cast<unsigned long long>(seed), out.c_str());
  return 0;
}

int check(const std::string& path) {
  std::string err;
  const auto file = aero::load_airframe_file(path, &err);
  if (!file) {
    std::fprintf(stderr, "apflight-airframe: %s\n", err.c_str());
    return 2;
  }
  std::printf("%s: %s format", path.c_str(), file->format.c_str());
  if (!file->vehicle) {
    std::printf(", no vehicle section (the plant's SIM_* parameters apply)\n");
    return 0;
  }
  const auto& v = *file->vehicle;
  const double tw = aero::thrust_to_weight(v.mass_kg, v.motor_max_thrust_n, kGravity_mps2);
  std::printf(
      ", mass %.3f kg, inertia [%.5f, %.5f, %.5f] kg m^2, wing %.3f m^2 x %.3f m,\n"
      "  motors %.2f N (thrust/weight %.2f, hover at %.0f %% of full thrust), arms "
      "%.3f / %.3f m, tau %.3f s\n",
      v.mass_kg, v.inertia_kgm2[0], v.inertia_kgm2[1], v.inertia_kgm2[2], v.wing_area_m2,
      v.wing_span_m, v.motor_max_thrust_n, tw, 100.0 / tw, v.motor_arm_y_m, v.motor_arm_z_m,
      v.motor_time_constant_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"apflight airframes: generate the seeded tail-sitter family, check a file"};
  app.footer("Exit status: 0 done, 1 a generated file failed its own check, 2 bad input.");
  apflight::cli::show_defaults(app);
  app.require_subcommand(1);
  uint64_t seed = 1;
  int count = 10;
  std::string out = "out/airframes";
  std::string path;
  auto* gen = app.add_subcommand("generate", "draw COUNT airframes of SEED into DIR");
  gen->add_option("--seed", seed, "family seed");
  gen->add_option("--count", count, "number of airframes")->check(CLI::Range(1, 100000));
  gen->add_option("--out", out, "output directory");
  auto* chk = app.add_subcommand("check", "load an airframe file and describe it");
  chk->add_option("file", path, "airframe file (.yaml or .json)")->required();
  if (const int rc = apflight::cli::parse(app, argc, argv); rc != apflight::cli::kNotDone)
    return rc;
  if (gen->parsed()) return generate(seed, count, out);
  return check(path);
}
