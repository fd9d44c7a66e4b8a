# SPDX-License-Identifier: BSD-3-Clause
add_executable(apflight_airframe main.cpp)
target_link_libraries(apflight_airframe PRIVATE apflight_build_flags apflight::airframe_family
  apflight::aero apflight::cli nlohmann_json::nlohmann_json)
set_target_properties(apflight_airframe PROPERTIES OUTPUT_NAME apflight-airframe RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
