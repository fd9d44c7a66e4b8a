# SPDX-License-Identifier: BSD-3-Clause
# apflight-dds-bench: latency and control-loop figures of the DDS offboard link.
if(TARGET apflight_module_dds_bridge)
  add_executable(apflight_dds_bench main.cpp)
  target_link_libraries(apflight_dds_bench PRIVATE apflight_modules apflight_gcs_lib apflight::cli)
  target_compile_definitions(apflight_dds_bench PRIVATE APFLIGHT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(apflight_dds_bench PROPERTIES OUTPUT_NAME apflight-dds-bench RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
