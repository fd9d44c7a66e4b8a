# SPDX-License-Identifier: BSD-3-Clause
# Integration tests that span several libraries, modules and processes, and the support code
# shared by the libraries' own tests.

# Checks on the source tree itself (every source file carries the licence line, the generated
# parameter reference and the results tables are current) and the tests of the tools behind them,
# of compare_runs.py and of bench_compare.py.
add_test(NAME tree_spdx COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/check_spdx.py --root ${CMAKE_SOURCE_DIR})
add_test(NAME tree_spdx_checker COMMAND ${APFLIGHT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tree/check_spdx_test.py)
# docs/parameters.md is what tools/param_gen.py makes of the module.yaml files (make param-docs).
add_test(NAME docs_parameters COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/param_gen.py
  --check ${CMAKE_SOURCE_DIR}/docs/parameters.md ${APFLIGHT_PARAM_FILES})
add_test(NAME tree_param_gen COMMAND ${APFLIGHT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tree/param_gen_test.py)
add_test(NAME tree_compare_runs COMMAND ${APFLIGHT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tree/compare_runs_test.py)
# docs/results.md's measured tables are what tools/results_tables.py makes of docs/results/*.json.
add_test(NAME docs_results_tables COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/results_tables.py check)
add_test(NAME tree_results_tables COMMAND ${APFLIGHT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tree/results_tables_test.py)
add_test(NAME tree_bench_compare COMMAND ${APFLIGHT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tree/bench_compare_test.py)
set_tests_properties(tree_spdx tree_spdx_checker docs_parameters tree_param_gen tree_compare_runs
  docs_results_tables tree_results_tables tree_bench_compare PROPERTIES TIMEOUT 60 LABELS tree)

add_library(apflight_test_support STATIC support/allocation_counter.cpp support/run_command.cpp
  support/sitl_flight.cpp support/offboard_vehicle.cpp support/pty_pair.cpp)
target_link_libraries(apflight_test_support PUBLIC apflight_build_flags nlohmann_json::nlohmann_json)
if(TARGET apflight_sitl)
  apflight_test(NAME rate_step SOURCES sitl/rate_step_test.cpp DEPENDS apflight_modules apflight::sitl_vehicle LABELS integration)
  if(NOT CMAKE_CROSSCOMPILING)
    apflight_test(NAME sitl_invariants SOURCES sitl/invariants_test.cpp
      ${CMAKE_SOURCE_DIR}/src/apps/apflight_sitl/invariants.cpp
      DEPENDS apflight_core apflight::dshot nlohmann_json::nlohmann_json)
    target_include_directories(test_sitl_invariants PRIVATE ${CMAKE_SOURCE_DIR}/src/apps)
    apflight_test(NAME flight_operator SOURCES sitl/flight_operator_test.cpp
      ${CMAKE_SOURCE_DIR}/src/apps/apflight_sitl/flight_operator.cpp
      DEPENDS apflight_core apflight::trajectory apflight::trajectory_msg apflight::commander)
    target_include_directories(test_flight_operator PRIVATE ${CMAKE_SOURCE_DIR}/src/apps)
  endif()
  if(CMAKE_CROSSCOMPILING)
    # Cross-compiled boards: one short hover flight under the emulator (the flight suite, which
    # starts the SITL binary from the test process, runs natively).
    add_test(NAME sitl_hover_emulated
      COMMAND ${APFLIGHT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sitl/check_flight.py
              ${CMAKE_BINARY_DIR}/test_runs/hover_emulated
              --max maxae_m=0.3 --max estimator.pos_rms_m=0.05 --max mpc_failures=0
              -- ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:apflight_sitl>
              --scenario hover --airframe lyu_global --quiet --no-plots)
    set_tests_properties(sitl_hover_emulated PROPERTIES TIMEOUT 900 LABELS integration)
  elseif(APFLIGHT_SANITIZE)
    # The whole stack under ASan + UBSan: one full-envelope circle flight (take-off, forward
    # transition, level flight, backward transition, landing) in the sanitized tree, where the
    # integration suite is too slow to run.
    add_test(NAME sitl_flight_sanitized
      COMMAND ${APFLIGHT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sitl/check_flight.py
              ${CMAKE_BINARY_DIR}/test_runs/circle_sanitized
              --max rmse_m=0.35 --max maxae_m=1.0 --max mpc_failures=0
              -- $<TARGET_FILE:apflight_sitl> --scenario circle --speed 12 --quiet --no-plots)
    set_tests_properties(sitl_flight_sanitized PROPERTIES TIMEOUT 1800 LABELS sanitized_flight)
  else()
    apflight_test(NAME sitl_flight SOURCES sitl/sitl_flight_test.cpp DEPENDS nlohmann_json::nlohmann_json apflight_test_support apflight::ulog TIMEOUT 600 LABELS integration)
    add_dependencies(test_sitl_flight apflight_sitl apflight_ulog_tool)
    apflight_test(NAME replan_flight SOURCES sitl/replan_flight_test.cpp DEPENDS nlohmann_json::nlohmann_json apflight_test_support TIMEOUT 300 LABELS integration)
    add_dependencies(test_replan_flight apflight_sitl)
    apflight_test(NAME px4_log SOURCES sitl/px4_log_test.cpp DEPENDS nlohmann_json::nlohmann_json apflight_test_support apflight::ulog apflight::geo Eigen3::Eigen TIMEOUT 600 LABELS integration)
    add_dependencies(test_px4_log apflight_sitl)
    if(TARGET apflight_gcs AND TARGET apflight_plan)
      apflight_test(NAME command_line SOURCES cli/command_line_test.cpp DEPENDS apflight_test_support)
      add_dependencies(test_command_line apflight_sitl apflight_ulog_tool apflight_gcs apflight_plan
        apflight_airframe)
    endif()
    apflight_test(NAME baseline_flight SOURCES sitl/baseline_flight_test.cpp DEPENDS apflight_test_support TIMEOUT 300 LABELS integration)
    add_dependencies(test_baseline_flight apflight_sitl)
    # Every fault of the fault table in docs/reliability.md, flown and checked (tools/fault_table.py).
    add_test(NAME fault_campaign COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/fault_table.py
      --build ${CMAKE_BINARY_DIR} --out ${CMAKE_BINARY_DIR}/test_runs/faults --jobs 1)
    set_tests_properties(fault_campaign PROPERTIES TIMEOUT 900 LABELS integration)
    # A small airframes campaign through GNU parallel, as the emitted job lists run on a cluster
    # (tools/setup.d/campaigns.sh installs parallel).
    find_program(APFLIGHT_GNU_PARALLEL parallel)
    if(APFLIGHT_GNU_PARALLEL AND TARGET apflight_airframe)
      add_test(NAME airframe_campaign_parallel COMMAND bash ${CMAKE_SOURCE_DIR}/tools/airframe_campaign_ci.sh
        ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/test_runs/airframes)
      set_tests_properties(airframe_campaign_parallel PROPERTIES TIMEOUT 600 LABELS integration)
    elseif(APFLIGHT_BUILD_TESTS)
      message(WARNING "GNU parallel missing (run tools/setup.sh): no airframe campaign test")
    endif()
  endif()
endif()
if(TARGET apflight_sitl AND TARGET apflight_gcs AND NOT CMAKE_CROSSCOMPILING)
  apflight_test(NAME dds_flight SOURCES dds/dds_flight_test.cpp
    DEPENDS apflight_gcs_lib apflight::offboard_validation apflight::param nlohmann_json::nlohmann_json apflight_test_support
    TIMEOUT 300 LABELS integration SERIAL)
  add_dependencies(test_dds_flight apflight_sitl apflight_gcs)
  apflight_test(NAME dds_mission SOURCES dds/dds_mission_test.cpp DEPENDS apflight_gcs_lib apflight_test_support
    TIMEOUT 200 LABELS integration SERIAL)
  add_dependencies(test_dds_mission apflight_sitl apflight_gcs)
  apflight_test(NAME dds_security SOURCES dds/dds_security_test.cpp
    DEPENDS apflight_gcs_lib apflight_test_support TIMEOUT 120 LABELS integration)
  add_dependencies(test_dds_security apflight_sitl apflight_gcs)
endif()
# MAVLink against an independent implementation, node-mavlink (tools/setup.sh installs it).
find_program(APFLIGHT_NODE node)
if(APFLIGHT_NODE AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME mavlink_message_table
    COMMAND ${APFLIGHT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mavlink/message_table_test.mjs
            ${CMAKE_SOURCE_DIR}/src/lib/mavlink/messages.yaml)
  set_tests_properties(mavlink_message_table PROPERTIES TIMEOUT 30)
endif()
if(TARGET apflight_sitl AND TARGET apflight_gcs AND TARGET apflight_plan AND TARGET apflight_module_mavlink AND APFLIGHT_NODE
   AND NOT CMAKE_CROSSCOMPILING AND NOT APFLIGHT_SANITIZE)
  add_test(NAME mavlink_flight
    COMMAND ${APFLIGHT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mavlink/mavlink_flight_test.mjs
            $<TARGET_FILE:apflight_sitl> $<TARGET_FILE:apflight_gcs> $<TARGET_FILE:apflight_plan>
            ${CMAKE_SOURCE_DIR}/config/dds/cyclonedds_loopback.xml ${CMAKE_BINARY_DIR}/test_runs/mavlink_flight)
  set_tests_properties(mavlink_flight PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE)
  add_test(NAME mavlink_mission
    COMMAND ${APFLIGHT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mavlink/mavlink_mission_test.mjs
            $<TARGET_FILE:apflight_sitl> ${CMAKE_BINARY_DIR}/test_runs/mavlink_mission)
  set_tests_properties(mavlink_mission PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE)
endif()
# The aarch64 image in the loop: its apflight under the emulator (qemu-user) on the board's end
# of the pty, the native apflight-sitl (the sitl/default tree, which make test builds first) on
# the other. Skipped (77) without that tree.
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR AND TARGET apflight
   AND TARGET apflight_module_hitl)
  set(APFLIGHT_HOST_BIN "${CMAKE_SOURCE_DIR}/build/sitl_default/bin" CACHE PATH
      "directory of the native apflight-sitl that flies the emulated board in HITL")
  add_test(NAME hitl_hover_emulated
    COMMAND bash -c "test -x \"$1/apflight-sitl\" || exit 77; shift; exec \"$@\"" hitl_hover_emulated
            ${APFLIGHT_HOST_BIN} ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/hitl_flight.py
            --bin ${APFLIGHT_HOST_BIN} --board-bin ${CMAKE_BINARY_DIR}/bin
            --board-emulator ${CMAKE_CROSSCOMPILING_EMULATOR}
            --out ${CMAKE_BINARY_DIR}/test_runs/hitl_hover_emulated --timeout 200 --realtime
            --stall-retries 1 -- --scenario hover)
  set_tests_properties(hitl_hover_emulated PROPERTIES TIMEOUT 450 LABELS integration RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77)
endif()
# Hardware in the loop on one machine: apflight-sitl --hitl on a pty, the native apflight board
# on its other end (tools/hitl_flight.py), the board in real-time mode. Wall-clock flights: run
# alone, and not under the sanitizers (which slow them past their deadlines).
if(TARGET apflight_sitl AND TARGET apflight AND TARGET apflight_module_hitl AND NOT CMAKE_CROSSCOMPILING
   AND NOT APFLIGHT_SANITIZE)
  add_test(NAME hitl_hover
    COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/hitl_flight.py --bin ${CMAKE_BINARY_DIR}/bin
            --out ${CMAKE_BINARY_DIR}/test_runs/hitl_hover --timeout 150 --realtime --stall-retries 1 -- --scenario hover)
  set_tests_properties(hitl_hover PROPERTIES TIMEOUT 350 LABELS integration RUN_SERIAL TRUE)
  # A 50 ms gap is flagged and ridden through; a 300 ms one is a loss and the vehicle lands.
  # Over the UDP link (loopback), so both kinds of link fly in the suite.
  add_test(NAME hitl_sensor_gaps
    COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/hitl_flight.py --bin ${CMAKE_BINARY_DIR}/bin
            --out ${CMAKE_BINARY_DIR}/test_runs/hitl_sensor_gaps --timeout 150 --realtime --udp --no-plots
            --expect-gaps 2 --expect-losses 1 --expect-board-land-after 8 10
            -- --scenario hover --hitl-gap 3:0.05 --hitl-gap 8:0.3)
  set_tests_properties(hitl_sensor_gaps PROPERTIES TIMEOUT 200 LABELS integration RUN_SERIAL TRUE)
  # The bundled waypoint route as a MAVLink mission: uploaded by the simulator's operator over the
  # HITL link itself, planned on the board, flown, then landed.
  add_test(NAME hitl_mission
    COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/hitl_flight.py --bin ${CMAKE_BINARY_DIR}/bin
            --out ${CMAKE_BINARY_DIR}/test_runs/hitl_mission --timeout 200 --realtime --stall-retries 1 --no-plots
            -- --scenario waypoints)
  set_tests_properties(hitl_mission PROPERTIES TIMEOUT 450 LABELS integration RUN_SERIAL TRUE)
  # The 10 m/s circle, flown by the ground station over the board's DDS link.
  add_test(NAME hitl_circle
    COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/hitl_flight.py --bin ${CMAKE_BINARY_DIR}/bin
            --out ${CMAKE_BINARY_DIR}/test_runs/hitl_circle --timeout 200 --dds-domain 61 --realtime --no-plots
            --stall-retries 1
            -- --scenario circle --speed 10)
  set_tests_properties(hitl_circle PROPERTIES TIMEOUT 450 LABELS integration RUN_SERIAL TRUE
    ENVIRONMENT CYCLONEDDS_URI=file://${CMAKE_SOURCE_DIR}/config/dds/cyclonedds_loopback.xml)
endif()
if(TARGET apflight_sitl AND TARGET apflight_module_mavlink AND NOT CMAKE_CROSSCOMPILING)
  apflight_test(NAME mavlink_serial SOURCES mavlink/serial_link_test.cpp
    DEPENDS apflight::mavlink apflight_test_support TIMEOUT 180 LABELS integration)
  add_dependencies(test_mavlink_serial apflight_sitl)
endif()

# Cross-vendor interoperability: Fast DDS (tools/setup.d/dds.sh installs it and fastddsgen).
find_package(fastrtps QUIET)
find_package(fastcdr QUIET)
find_program(APFLIGHT_FASTDDSGEN fastddsgen)
if(TARGET apflight_sitl AND TARGET apflight_gcs AND NOT CMAKE_CROSSCOMPILING AND fastrtps_FOUND AND fastcdr_FOUND AND APFLIGHT_FASTDDSGEN)
  add_subdirectory(dds/fastdds_peer)
  apflight_test(NAME dds_interop SOURCES dds/dds_interop_test.cpp
    DEPENDS apflight_gcs_lib apflight_test_support TIMEOUT 120 LABELS integration)
  add_dependencies(test_dds_interop apflight_sitl fastdds_vehicle_state_sub)
elseif(APFLIGHT_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING)
  message(WARNING "Fast DDS or fastddsgen missing (run tools/setup.sh): no DDS interoperability test")
endif()

# README.md describes the product as built: its options, make targets and links exist and its
# commands run as written (tools/check_readme.py --run), and the checker catches what it claims to.
if(TARGET apflight_sitl AND TARGET apflight_gcs AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME docs_readme COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/check_readme.py
    --bin ${CMAKE_BINARY_DIR}/bin --root ${CMAKE_SOURCE_DIR} --run)
  add_test(NAME docs_readme_checker COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tree/check_readme_test.sh
    ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/check_readme.py ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
  # docs_readme flies the README's flights: an integration test (not under the sanitizers).
  set_tests_properties(docs_readme PROPERTIES LABELS "docs;integration" TIMEOUT 300)
  set_tests_properties(docs_readme_checker PROPERTIES LABELS docs TIMEOUT 120)
endif()
