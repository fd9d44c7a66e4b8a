# Integration tests that span several libraries, modules and processes, and the support code
# shared by the libraries' own tests.
add_library(apflight_test_support STATIC support/allocation_counter.cpp support/run_command.cpp)
target_link_libraries(apflight_test_support PUBLIC apflight_build_flags)
if(TARGET apflight_sitl)
  apflight_test(NAME sitl_flight SOURCES sitl/sitl_flight_test.cpp DEPENDS nlohmann_json::nlohmann_json apflight_test_support TIMEOUT 600 LABELS integration)
  add_dependencies(test_sitl_flight apflight_sitl apflight_ulog_tool)
  apflight_test(NAME rate_step SOURCES sitl/rate_step_test.cpp DEPENDS apflight_modules apflight::sitl_vehicle LABELS integration)
endif()
if(TARGET apflight_sitl AND TARGET apflight_gcs)
  apflight_test(NAME dds_flight SOURCES dds/dds_flight_test.cpp
    DEPENDS apflight_gcs_lib apflight::offboard_validation nlohmann_json::nlohmann_json apflight_test_support
    TIMEOUT 300 LABELS integration)
  add_dependencies(test_dds_flight apflight_sitl apflight_gcs)
endif()
