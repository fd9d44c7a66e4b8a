# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME planner SOURCES planner_module.cpp DEPENDS apflight::mission_planner apflight::trajectory_msg)
if(CONFIG_MODULES_PLANNER)
  apflight_test(NAME planner_module SOURCES test/planner_module_test.cpp DEPENDS apflight_module_planner)
endif()
