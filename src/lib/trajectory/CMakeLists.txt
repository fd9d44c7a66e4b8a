# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME trajectory SOURCES poly_trajectory.cpp flight_phases.cpp window.cpp DEPENDS Eigen3::Eigen)
apflight_library(NAME trajectory_json SOURCES trajectory_json.cpp
  DEPENDS apflight::trajectory nlohmann_json::nlohmann_json)
apflight_test(NAME trajectory SOURCES test/poly_trajectory_test.cpp test/trajectory_json_test.cpp test/window_test.cpp
  DEPENDS apflight::trajectory_json)
apflight_fuzz(NAME trajectory_json SOURCES fuzz/trajectory_json_fuzz.cpp DEPENDS apflight::trajectory_json)
