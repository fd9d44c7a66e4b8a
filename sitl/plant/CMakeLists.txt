# SPDX-License-Identifier: BSD-3-Clause
# SITL plant: CVODE rigid-body tail-sitter with motors, aerodynamics and ground contact.
apflight_library(NAME plant
  SOURCES plant.cpp plant_dynamics.cpp plant_params.cpp continuous_aero.cpp
  DEPENDS Eigen3::Eigen SUNDIALS::cvode apflight::motor apflight::aero)
# Headers are included as "plant/plant.hpp".
target_include_directories(apflight_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

apflight_test(NAME plant
  SOURCES test/plant_physics_test.cpp test/plant_reference_test.cpp test/plant_contact_test.cpp
          test/plant_robustness_test.cpp test/plant_crosswind_test.cpp
          test/plant_envelope_test.cpp
  DEPENDS apflight::plant apflight::aero)
# With the lyu_global airframe through the aero library's loader.
apflight_benchmark(SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench/plant_bench.cpp
  DEPENDS apflight::plant apflight::sensors apflight::aero)
