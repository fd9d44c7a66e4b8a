# SPDX-License-Identifier: BSD-3-Clause
# Aerodynamic models of the virtual airframes (plant data; see sitl/airframes/README.md).
apflight_library(NAME aero
  SOURCES air_angles.cpp bspline.cpp phi_theory_model.cpp ma_bspline_model.cpp
          lyu_global_model.cpp sideslip_model.cpp airframe_fields.cpp airframe_loader.cpp
          vehicle_description.cpp
  DEPENDS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)
# Fallback for default_airframe_dir() when neither APFLIGHT_AIRFRAME_DIR nor APFLIGHT_SOURCE_DIR is set.
set_source_files_properties(airframe_loader.cpp PROPERTIES COMPILE_DEFINITIONS
  "APFLIGHT_AERO_DEFAULT_AIRFRAME_DIR=\"${CMAKE_SOURCE_DIR}/sitl/airframes\"")

apflight_test(NAME aero
  SOURCES test/air_angles_test.cpp test/bspline_test.cpp test/aero_models_test.cpp
          test/airframe_loader_test.cpp test/allocation_test.cpp
          test/sideslip_model_test.cpp
  DEPENDS apflight::aero apflight_test_support)
apflight_benchmark(SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench/aero_bench.cpp DEPENDS apflight::aero)
