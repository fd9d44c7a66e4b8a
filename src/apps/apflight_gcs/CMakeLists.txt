# SPDX-License-Identifier: BSD-3-Clause
# apflight-gcs: the ground station of the DDS offboard link.
add_library(apflight_gcs_lib STATIC gcs_link.cpp fly.cpp telemetry_view.cpp param_command.cpp)
target_include_directories(apflight_gcs_lib PUBLIC ${CMAKE_SOURCE_DIR}/src/apps)
target_link_libraries(apflight_gcs_lib PUBLIC apflight::dds_topics apflight::trajectory_msg
  apflight::trajectory nlohmann_json::nlohmann_json)
add_executable(apflight_gcs main.cpp param_cli.cpp)
target_link_libraries(apflight_gcs PRIVATE apflight_gcs_lib apflight::planner apflight::trajectory_json apflight::cli)
target_compile_definitions(apflight_gcs PRIVATE APFLIGHT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(apflight_gcs PROPERTIES OUTPUT_NAME apflight-gcs RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
