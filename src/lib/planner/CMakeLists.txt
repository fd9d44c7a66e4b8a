# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME planner SOURCES corridor.cpp planner.cpp replan.cpp route.cpp scenario.cpp
  DEPENDS apflight::geo apflight::minco apflight::trajectory apflight::flatness apflight::lbfgs yaml-cpp Eigen3::Eigen)
apflight_test(NAME planner SOURCES test/corridor_test.cpp test/planner_test.cpp test/replan_test.cpp
  test/route_test.cpp test/scenario_test.cpp
  DEPENDS apflight::planner TIMEOUT 300)
apflight_benchmark(SOURCES bench/planner_bench.cpp DEPENDS apflight::planner)
apflight_fuzz(NAME scenario_yaml SOURCES fuzz/scenario_yaml_fuzz.cpp DEPENDS apflight::planner)
