# SPDX-License-Identifier: BSD-3-Clause
add_executable(apflight_plan main.cpp)
target_link_libraries(apflight_plan PRIVATE apflight_build_flags apflight::planner
  apflight::trajectory_json apflight::cli nlohmann_json::nlohmann_json)
target_compile_definitions(apflight_plan PRIVATE APFLIGHT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(apflight_plan PROPERTIES OUTPUT_NAME apflight-plan RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
