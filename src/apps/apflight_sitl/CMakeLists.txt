# SPDX-License-Identifier: BSD-3-Clause
# apflight-sitl: the stack + the simulated vehicle in lockstep.
add_executable(apflight_sitl main.cpp flight_operator.cpp flight_metrics.cpp faults.cpp invariants.cpp
  offboard_flight.cpp active_reference.cpp replan_script.cpp flight_plots.cpp hitl_plant_link.cpp
  hitl_operator.cpp hitl_flight.cpp hitl_ground_station.cpp)
target_include_directories(apflight_sitl PRIVATE ${CMAKE_SOURCE_DIR}/src/apps)
target_link_libraries(apflight_sitl PRIVATE apflight_modules apflight::sitl_vehicle apflight::planner
  apflight::trajectory apflight::trajectory_json apflight::trajectory_msg apflight::work_queue_options apflight::cli nlohmann_json::nlohmann_json
  apflight::commander apflight::wind apflight::dshot apflight::vehicle_params apflight::ekf apflight::process apflight::hitl apflight_gcs_lib)
target_compile_definitions(apflight_sitl PRIVATE APFLIGHT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  APFLIGHT_BIN_DIR="${CMAKE_BINARY_DIR}/bin" APFLIGHT_CONFIGURED_PYTHON="${APFLIGHT_PYTHON}")
set_target_properties(apflight_sitl PROPERTIES OUTPUT_NAME apflight-sitl RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
