// SPDX-License-Identifier: BSD-3-Clause
#include "aero/airframe_loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "aero/air_angles.hpp"

namespace {

namespace aero = apflight::aero;
namespace fs = std::filesystem;

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Line (1-based) of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

const char* kVehicleYaml =
    "vehicle:\n"
    "  mass_kg: 3.0\n"
    "  inertia_kgm2: [0.03, 0.028, 0.035]\n"
    "  motor_arm_y_m: 0.25\n"
    "  motor_arm_z_m: 0.3\n"
    "  motor_torque_coefficient_m: 0.016\n"
    "  motor_max_thrust_n: 15.0\n"
    "  motor_quadratic_k: 0.7\n"
    "  motor_time_constant_s: 0.08\n"
    "  wing_area_m2: 0.35\n"
    "  wing_span_m: 1.3\n";

// A scratch directory with edited copies of the shipped files.
class AirframeLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    source_ = aero::default_airframe_dir();
    ASSERT_TRUE(fs::exists(source_ / "lyu_global.json")) << source_;
    scratch_ = fs::temp_directory_path() /
               ("apflight_aero_test_" +
                std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  void TearDown() override { fs::remove_all(scratch_); }

  // Copies `file` into scratch with the first occurrence of `from` replaced by `to`.
  fs::path edited(const std::string& file, const std::string& from, const std::string& to) {
    std::string text = read(source_ / file);
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const fs::path out = scratch_ / file;
    std::ofstream(out) << text;
    return out;
  }

  // A bundled file with `from` replaced by `to` (empty from: `to` appended), as `name`.
  fs::path variant(const std::string& bundled, const std::string& from, const std::string& to,
                   const std::string& name) {
    std::string text = read(source_ / bundled);
    if (from.empty()) {
      text += to;
    } else {
      const auto at = text.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) text.replace(at, from.size(), to);
    }
    const fs::path out = scratch_ / name;
    std::ofstream(out) << text;
    return out;
  }

  // The error of loading `file`, which must fail, checked to start with "file:line: ".
  std::string refused(const fs::path& file, int line) {
    std::string error;
    EXPECT_FALSE(aero::load_airframe_file(file, &error)) << file;
    const std::string prefix = file.string() + ":" + std::to_string(line) + ": ";
    EXPECT_EQ(error.rfind(prefix, 0), 0u) << "expected " << prefix << " in: " << error;
    return error;
  }

  fs::path source_;
  fs::path scratch_;
};

TEST_F(AirframeLoader, LoadsEveryNamedAirframe) {
  const auto names = aero::airframe_names();
  ASSERT_EQ(names.size(), 3u);
  for (const std::string& name : names) {
    std::string error;
    const auto model = aero::load_airframe(name, source_, &error);
    ASSERT_TRUE(model) << name << ": " << error;
    EXPECT_EQ(std::string(model->name()), name);
    // Each model produces a non-trivial force at 10 m/s, 10 deg.
    EXPECT_GT(aero::wrench_at(*model, 10.0, 0.17, 0.0).force_b_n.norm(), 0.5) << name;
  }
}

TEST_F(AirframeLoader, UnknownNameAndMissingFile) {
  std::string error;
  EXPECT_FALSE(aero::load_airframe("flying_brick", source_, &error));
  EXPECT_NE(error.find("unknown airframe 'flying_brick'"), std::string::npos) << error;
  EXPECT_FALSE(aero::load_airframe("ma_bspline", scratch_, &error));
  EXPECT_NE(error.find((scratch_ / "ma_bspline.yaml").string()), std::string::npos) << error;
  EXPECT_NE(error.find("not found"), std::string::npos) << error;
  EXPECT_FALSE(aero::load_airframe("lyu_global", scratch_ / "nowhere", &error));
  EXPECT_NE(error.find("lyu_global.json"), std::string::npos) << error;
}

TEST_F(AirframeLoader, TruncatedVectors) {
  std::string error;
  // Drop the last cx coefficient.
  auto file = edited("ma_bspline.yaml", ",\n  -0.07751603842136269, -0.08832104326527565]",
                     ",\n  -0.07751603842136269]");
  EXPECT_FALSE(aero::load_ma_bspline(file, &error));
  EXPECT_NE(error.find(file.string()), std::string::npos) << error;
  EXPECT_NE(error.find("cx: has 21 coefficients, expected 22"), std::string::npos) << error;
  // Drop the last kCn entry.
  file = edited("lyu_global.json", "0.0685, 0.024]", "0.0685]");
  EXPECT_FALSE(aero::load_lyu_global(file, &error));
  EXPECT_NE(error.find("kCn has 11 entries, expected 12"), std::string::npos) << error;
  // A 2-entry phi row.
  file = edited("phi_theory.yaml", "[0.0, 0.0, 0.0]", "[0.0, 0.0]");
  EXPECT_FALSE(aero::load_phi_theory(file, &error));
  EXPECT_NE(error.find("phi[1] has 2 entries, expected 3"), std::string::npos) << error;
}

TEST_F(AirframeLoader, NonFiniteAndNonNumericValues) {
  std::string error;
  auto file = edited("ma_bspline.yaml", "0.31795166477670894", ".nan");
  EXPECT_FALSE(aero::load_ma_bspline(file, &error));
  EXPECT_NE(error.find("'cz_coefs' entry 0 is not finite"), std::string::npos) << error;
  file = edited("phi_theory.yaml", "-0.28810194682436063", ".inf");
  EXPECT_FALSE(aero::load_phi_theory(file, &error));
  EXPECT_NE(error.find("not finite"), std::string::npos) << error;
  file = edited("ma_bspline.yaml", "0.13766225063171833", "big");
  EXPECT_FALSE(aero::load_ma_bspline(file, &error));
  EXPECT_NE(error.find("scale_factor"), std::string::npos) << error;
  // JSON has no NaN literal: a parse error, reported with the file name.
  file = edited("lyu_global.json", "-2.8465", "NaN");
  EXPECT_FALSE(aero::load_lyu_global(file, &error));
  EXPECT_NE(error.find(file.string()), std::string::npos) << error;
  EXPECT_NE(error.find("JSON parse error"), std::string::npos) << error;
  file = edited("lyu_global.json", "-2.8465", "\"x\"");
  EXPECT_FALSE(aero::load_lyu_global(file, &error));
  EXPECT_NE(error.find("'kCL' entry 0 is not a number"), std::string::npos) << error;
  file = edited("lyu_global.json", "\"rho\": 1.185", "\"rho\": -1.0");
  EXPECT_FALSE(aero::load_lyu_global(file, &error));
  EXPECT_NE(error.find("rho must be finite and > 0"), std::string::npos) << error;
}

TEST_F(AirframeLoader, KnotProblems) {
  std::string error;
  // Swap the cx knots 6 and 7 (-130 and -80 deg).
  auto file = edited("ma_bspline.yaml", "-2.2689280275926285, -1.3962634015954636",
                     "-1.3962634015954636, -2.2689280275926285");
  EXPECT_FALSE(aero::load_ma_bspline(file, &error));
  EXPECT_NE(error.find("cx: knots decrease at index 7"), std::string::npos) << error;
  // A domain other than [-pi, pi] (the cz vector starts at -3.0).
  const std::string cz_start =
      "cz_knots: [-3.14159265358979, -3.14159265358979, "
      "-3.14159265358979, -3.14159265358979,";
  file = edited("ma_bspline.yaml", cz_start, "cz_knots: [-3.0, -3.0, -3.0, -3.0,");
  EXPECT_FALSE(aero::load_ma_bspline(file, &error));
  EXPECT_NE(error.find("expected [-pi, pi]"), std::string::npos) << error;
  // Syntax error.
  file = edited("ma_bspline.yaml", "cx_coefs: [", "cx_coefs: [[");
  EXPECT_FALSE(aero::load_ma_bspline(file, &error));
  EXPECT_NE(error.find("YAML parse error"), std::string::npos) << error;
}

// load_airframe_file: every bundled format by path, the vehicle and sideslip sections, the
// pitching-moment spline, and bad files refused with file:line and the reason.

TEST_F(AirframeLoader, EveryBundledFormatByPathWithoutAVehicle) {
  for (const std::string& name : aero::airframe_names()) {
    std::string error;
    const fs::path path = source_ / aero::airframe_file_name(name);
    const auto file = aero::load_airframe_file(path, &error);
    ASSERT_TRUE(file) << error;
    EXPECT_EQ(file->format, name);
    EXPECT_FALSE(file->vehicle);
    // The same model as by name: same wrench at 10 m/s, 10 deg, 5 deg of sideslip.
    const auto named = aero::load_airframe(name, source_, &error);
    ASSERT_TRUE(named) << error;
    const auto a = aero::wrench_at(*file->model, 10.0, 0.17, 0.09);
    const auto b = aero::wrench_at(*named, 10.0, 0.17, 0.09);
    EXPECT_TRUE(a.force_b_n.isApprox(b.force_b_n)) << name;
    EXPECT_TRUE(a.moment_b_nm.isApprox(b.moment_b_nm, 1e-12) || a.moment_b_nm.norm() < 1e-12);
  }
}

TEST_F(AirframeLoader, VehicleSectionInYamlAndJson) {
  std::string error;
  const auto yaml = variant("ma_bspline.yaml", "", kVehicleYaml, "heavy.yaml");
  const auto file = aero::load_airframe_file(yaml, &error);
  ASSERT_TRUE(file) << error;
  ASSERT_TRUE(file->vehicle);
  EXPECT_DOUBLE_EQ(file->vehicle->mass_kg, 3.0);
  EXPECT_DOUBLE_EQ(file->vehicle->inertia_kgm2[2], 0.035);
  EXPECT_DOUBLE_EQ(file->vehicle->motor_max_thrust_n, 15.0);
  EXPECT_DOUBLE_EQ(file->vehicle->roll_damping_per_rad, -0.45);  // optional, the default
  // The sideslip reference is the file's wing: side force scales with S (0.35 against 0.25).
  const auto bundled = aero::load_airframe("ma_bspline", source_, &error);
  const auto w_file = aero::wrench_at(*file->model, 10.0, 0.1, 0.1);
  const auto w_bundled = aero::wrench_at(*bundled, 10.0, 0.1, 0.1);
  EXPECT_NEAR(w_file.force_b_n.y() / w_bundled.force_b_n.y(), 0.35 / 0.25, 1e-9);

  const auto json = variant("lyu_global.json", "\"rho\": 1.185,",
                            "\"rho\": 1.185,\n  \"vehicle\": {\"mass_kg\": 2.5, \"inertia_kgm2\": "
                            "[0.02, 0.02, 0.025], \"motor_arm_y_m\": 0.23, \"motor_arm_z_m\": 0.3, "
                            "\"motor_torque_coefficient_m\": 0.016, \"motor_max_thrust_n\": 12, "
                            "\"motor_quadratic_k\": 0.7, \"motor_time_constant_s\": 0.076, "
                            "\"wing_area_m2\": 0.25, \"wing_span_m\": 1.1},",
                            "lyu_heavy.json");
  const auto lyu = aero::load_airframe_file(json, &error);
  ASSERT_TRUE(lyu) << error;
  EXPECT_EQ(lyu->format, "lyu_global");
  ASSERT_TRUE(lyu->vehicle);
  EXPECT_DOUBLE_EQ(lyu->vehicle->mass_kg, 2.5);
}

TEST_F(AirframeLoader, MissingVehicleFieldNamedWithItsLine) {
  const auto file = variant("ma_bspline.yaml", "", std::string(kVehicleYaml), "x.yaml");
  // Drop motor_time_constant_s: reported where the vehicle mapping starts (its first field).
  std::string edited = read(file);
  edited.replace(edited.find("  motor_time_constant_s: 0.08\n"), 29, "");
  std::ofstream(file) << edited;
  const std::string error = refused(file, line_of(edited, "  mass_kg"));
  EXPECT_NE(error.find("missing field 'motor_time_constant_s'"), std::string::npos) << error;
}

TEST_F(AirframeLoader, VehicleThatCannotHoverIsRefused) {
  // 4 x 7 N = 28 N < 3 kg x g = 29.4 N.
  std::string vehicle = kVehicleYaml;
  vehicle.replace(vehicle.find("15.0"), 4, "7.0");
  const auto file = variant("phi_theory.yaml", "", vehicle, "weak.yaml");
  const std::string error = refused(file, line_of(read(file), "motor_max_thrust_n"));
  EXPECT_NE(error.find("cannot hover"), std::string::npos) << error;
  // Just enough thrust loads.
  vehicle.replace(vehicle.find("7.0"), 3, "7.4");
  std::ofstream(file) << read(source_ / "phi_theory.yaml") + vehicle;
  std::string e;
  EXPECT_TRUE(aero::load_airframe_file(file, &e)) << e;
}

TEST_F(AirframeLoader, UnphysicalVehicleValuesAreRefused) {
  std::string vehicle = kVehicleYaml;
  vehicle.replace(vehicle.find("[0.03, 0.028, 0.035]"), 20, "[0.01, 0.01, 0.035]");
  auto file = variant("ma_bspline.yaml", "", vehicle, "inertia.yaml");
  std::string error = refused(file, line_of(read(file), "inertia_kgm2"));
  EXPECT_NE(error.find("rigid body"), std::string::npos) << error;
  vehicle = kVehicleYaml;
  vehicle.replace(vehicle.find("mass_kg: 3.0"), 12, "mass_kg: .nan");
  file = variant("ma_bspline.yaml", "", vehicle, "nan.yaml");
  error = refused(file, line_of(read(file), "mass_kg"));
  EXPECT_NE(error.find("'mass_kg' is not finite"), std::string::npos) << error;
}

TEST_F(AirframeLoader, NonMonotoneAndNonFiniteTablesNamedWithTheirLine) {
  // Swapped cx knots: the line of cx_knots.
  auto file = variant("ma_bspline.yaml", "-2.2689280275926285, -1.3962634015954636",
                      "-1.3962634015954636, -2.2689280275926285", "knots.yaml");
  std::string error = refused(file, line_of(read(file), "cx_knots"));
  EXPECT_NE(error.find("cx: knots decrease at index 7"), std::string::npos) << error;
  // A NaN coefficient: the line of that entry (the first cz coefficient).
  file = variant("ma_bspline.yaml", "0.31795166477670894", ".nan", "nan.yaml");
  error = refused(file, line_of(read(file), ".nan"));
  EXPECT_NE(error.find("'cz_coefs' entry 0 is not finite"), std::string::npos) << error;
  // A missing table: where the top-level mapping starts (its first field).
  file = variant("ma_bspline.yaml", "cz_coefs:", "cz_coefficients:", "missing.yaml");
  error = refused(file, line_of(read(file), "scale_factor:"));
  EXPECT_NE(error.find("missing field 'cz_coefs'"), std::string::npos) << error;
  // JSON: a short table on its own line, a syntax error on the line it is on.
  file = variant("lyu_global.json", "0.0685, 0.024]", "0.0685]", "short.json");
  error = refused(file, line_of(read(file), "\"kCn\""));
  EXPECT_NE(error.find("kCn has 11 entries, expected 12"), std::string::npos) << error;
  file = variant("lyu_global.json", "-2.8465", "NaN", "nan.json");
  error = refused(file, line_of(read(file), "NaN"));
  EXPECT_NE(error.find("JSON parse error"), std::string::npos) << error;
}

TEST_F(AirframeLoader, UnknownFormatAndSideslipFields) {
  const fs::path file = scratch_ / "unknown.yaml";
  std::ofstream(file) << "wing: {area: 0.3}\n";
  std::string error = refused(file, 1);
  EXPECT_NE(error.find("not an airframe"), std::string::npos) << error;
  const auto typo =
      variant("ma_bspline.yaml", "", "sideslip:\n  side_force_slop_per_rad: -0.3\n", "typo.yaml");
  error = refused(typo, line_of(read(typo), "side_force_slop"));
  EXPECT_NE(error.find("unknown field 'side_force_slop_per_rad'"), std::string::npos) << error;
  const auto scalar = variant("ma_bspline.yaml", "", "vehicle: 3\n", "scalar.yaml");
  error = refused(scalar, line_of(read(scalar), "vehicle: 3"));
  EXPECT_NE(error.find("'vehicle' missing or not a mapping"), std::string::npos) << error;
  const auto complex_key =
      variant("ma_bspline.yaml", "", "sideslip:\n  ? [1, 2]\n  : 3\n", "key.yaml");
  error = refused(complex_key, line_of(read(complex_key), "? [1, 2]"));
  EXPECT_NE(error.find("sideslip: unknown field"), std::string::npos) << error;
  const auto good =
      variant("ma_bspline.yaml", "", "sideslip:\n  side_force_slope_per_rad: -0.76\n", "good.yaml");
  const auto loaded = aero::load_airframe_file(good, &error);
  ASSERT_TRUE(loaded) << error;
  const auto bundled = aero::load_airframe("ma_bspline", source_, &error);
  // Pure sideslip at alpha = 0: only the linear term differs, twice as large.
  const double ratio = aero::wrench_at(*loaded->model, 10.0, 0.0, 0.02).force_b_n.y() /
                       aero::wrench_at(*bundled, 10.0, 0.0, 0.02).force_b_n.y();
  EXPECT_GT(ratio, 1.9);
  EXPECT_LT(ratio, 2.0);
}

TEST_F(AirframeLoader, PitchingMomentSpline) {
  // Cm = 0.1 m everywhere (control points all 0.1): M_By = scale_factor V^2 cos(beta) 0.1.
  const std::string knots =
      "cm_knots: [-3.14159265358979, -3.14159265358979, -3.14159265358979, -3.14159265358979,\n"
      "  0.0, 3.14159265358979, 3.14159265358979, 3.14159265358979, 3.14159265358979]\n";
  auto file = variant("ma_bspline.yaml", "", knots + "cm_coefs: [0.1, 0.1, 0.1, 0.1, 0.1]\n",
                      "moment.yaml");
  std::string error;
  const auto loaded = aero::load_airframe_file(file, &error);
  ASSERT_TRUE(loaded) << error;
  const auto w = aero::wrench_at(*loaded->model, 10.0, 0.3, 0.0);
  EXPECT_NEAR(w.moment_b_nm.y(), 0.13766225063171833 * 100.0 * 0.1, 1e-9);
  // Knots without coefficients.
  file = variant("ma_bspline.yaml", "", knots, "half.yaml");
  error = refused(file, line_of(read(file), "cm_knots"));
  EXPECT_NE(error.find("cm_knots and cm_coefs"), std::string::npos) << error;
}

}  // namespace
