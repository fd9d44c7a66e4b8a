#include "aero/airframe_loader.hpp"

#include <gtest/gtest.h>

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

}  // namespace
