# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME mission_planner SOURCES mission_planner.cpp DEPENDS apflight::planner apflight::trajectory)
apflight_test(NAME mission_planner SOURCES test/mission_planner_test.cpp DEPENDS apflight::mission_planner TIMEOUT 120)
