// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory/trajectory_json.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

using apflight::trajectory::parse_trajectory_json;
using apflight::trajectory::PieceCoeffs;
using apflight::trajectory::PolyTrajectory;
using apflight::trajectory::read_trajectory_file;
using apflight::trajectory::trajectory_to_json;
using apflight::trajectory::write_trajectory_file;
using nlohmann::json;

namespace {
PolyTrajectory make_trajectory(int n) {
  PolyTrajectory t;
  for (int i = 0; i < n; ++i) {
    PieceCoeffs c = PieceCoeffs::Random() * 3.0;
    c(7, 2) = 1.0 / 3.0 + i * 1e-13;  // not exactly representable in short decimal
    EXPECT_TRUE(t.push_back(0.37 + 0.1 * i, c));
  }
  return t;
}
json good_json() {
  json j;
  std::string err;
  EXPECT_TRUE(trajectory_to_json(make_trajectory(3), json{{"v_max_mps", 12.0}}, &j, &err)) << err;
  return j;
}
// Expects rejection with an error message that mentions `needle`.
void expect_rejected(const json& j, const std::string& needle) {
  const auto r = parse_trajectory_json(j.dump());
  EXPECT_FALSE(r.ok) << j.dump();
  EXPECT_NE(r.error.find(needle), std::string::npos) << "error was: " << r.error;
}
}  // namespace

TEST(TrajectoryJson, RoundTripIsBitExact) {
  const PolyTrajectory t = make_trajectory(5);
  const auto path = (std::filesystem::temp_directory_path() / "apflight_traj_rt.json").string();
  std::string err;
  ASSERT_TRUE(write_trajectory_file(path, t, json{{"rho", 512.0}, {"name", "x"}}, &err)) << err;
  const auto r = read_trajectory_file(path);
  std::remove(path.c_str());
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.file.trajectory.num_pieces(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(r.file.trajectory.piece(i).duration_s, t.piece(i).duration_s);
    EXPECT_EQ(r.file.trajectory.piece(i).coeffs, t.piece(i).coeffs);
  }
  EXPECT_EQ(r.file.planner_params["rho"].get<double>(), 512.0);
  EXPECT_EQ(r.file.trajectory.position(1.234), t.position(1.234));
}

TEST(TrajectoryJson, WriterRejectsInvalidTrajectory) {
  json j;
  std::string err;
  EXPECT_FALSE(trajectory_to_json(PolyTrajectory{}, json::object(), &j, &err));
  EXPECT_FALSE(err.empty());
  EXPECT_FALSE(trajectory_to_json(make_trajectory(1), json::array(), &j, &err));
}

TEST(TrajectoryJson, RejectsEachBadInput) {
  EXPECT_FALSE(parse_trajectory_json("{not json").ok);
  EXPECT_FALSE(parse_trajectory_json("[1,2]").ok);
  EXPECT_FALSE(parse_trajectory_json("{\"pieces\": [ {\"duration_s\": NaN } ]}").ok);
  EXPECT_FALSE(read_trajectory_file("/nonexistent/dir/traj.json").ok);
  json j;
  j = good_json();
  j.erase("format");
  expect_rejected(j, "format");
  j = good_json();
  j["format"] = "other";
  expect_rejected(j, "format");
  j = good_json();
  j.erase("version");
  expect_rejected(j, "version");
  j = good_json();
  j["version"] = 2;
  expect_rejected(j, "unsupported version 2");
  j = good_json();
  j["extra"] = 1;
  expect_rejected(j, "unknown key 'extra'");
  j = good_json();
  j.erase("pieces");
  expect_rejected(j, "pieces");
  j = good_json();
  j["pieces"] = json::array();
  expect_rejected(j, "empty");
  j = good_json();
  j["pieces"][1].erase("duration_s");
  expect_rejected(j, "piece 1: missing");
  j = good_json();
  j["pieces"][0]["duration_s"] = -0.5;
  expect_rejected(j, "positive");
  j = good_json();
  j["pieces"][0]["duration_s"] = 0.0;
  expect_rejected(j, "positive");
  j = good_json();
  j["pieces"][0]["duration_s"] = nullptr;
  expect_rejected(j, "finite");  // NaN
  j = good_json();
  j["pieces"][0]["duration_s"] = "1";
  expect_rejected(j, "finite");
  j = good_json();
  j["pieces"][2]["coefficients"][3][1] = nullptr;
  expect_rejected(j, "[3][1]");
  j = good_json();  // fuzzing found: finite but overflowing within the piece
  j["pieces"][0]["coefficients"][7][0] = 1e300;
  expect_rejected(j, "piece 0: piece position or a derivative exceeds 1e6");
  j = good_json();
  j["pieces"][0]["coefficients"].erase(7);
  expect_rejected(j, "8 rows");
  j = good_json();
  j["pieces"][0]["coefficients"][2] = json{1.0, 2.0};
  expect_rejected(j, "row 2");
  j = good_json();
  j["pieces"][0].erase("coefficients");
  expect_rejected(j, "coefficients");
  j = good_json();
  j["pieces"][0]["x"] = 1;
  expect_rejected(j, "unknown key 'x'");
  j = good_json();
  j["total_duration_s"] = 99.0;
  expect_rejected(j, "total_duration_s");
  j = good_json();
  j["planner"] = 3;
  expect_rejected(j, "planner");
  j = good_json();
  j["frame"] = "ENU";
  expect_rejected(j, "NED");
  // Overflowing literal parses to inf and must be caught.
  {
    std::string text = good_json().dump();
    const auto pos = text.find("\"duration_s\":") + 13;
    const auto end = text.find_first_of(",}", pos);
    text.replace(pos, end - pos, "1e400");
    const auto r = parse_trajectory_json(text);
    EXPECT_FALSE(r.ok);
  }
  j = good_json();
  const json one_piece = j["pieces"][0];
  j["pieces"] = json::array();
  for (int i = 0; i < 65; ++i) j["pieces"].push_back(one_piece);
  j.erase("total_duration_s");
  expect_rejected(j, "65 pieces");
  j["pieces"].erase(64);
  EXPECT_TRUE(parse_trajectory_json(j.dump()).ok);  // exactly 64 is fine
  EXPECT_TRUE(parse_trajectory_json(good_json().dump()).ok);
}
