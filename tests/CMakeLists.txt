# Integration tests that span several libraries, modules and processes, and the support code
# shared by the libraries' own tests.
add_library(apflight_test_support STATIC support/allocation_counter.cpp support/run_command.cpp)
target_link_libraries(apflight_test_support PUBLIC apflight_build_flags)
if(TARGET apflight_sitl)
  apflight_test(NAME rate_step SOURCES sitl/rate_step_test.cpp DEPENDS apflight_modules apflight::sitl_vehicle LABELS integration)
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
  else()
    apflight_test(NAME sitl_flight SOURCES sitl/sitl_flight_test.cpp DEPENDS nlohmann_json::nlohmann_json apflight_test_support TIMEOUT 600 LABELS integration)
    add_dependencies(test_sitl_flight apflight_sitl apflight_ulog_tool)
  endif()
endif()
