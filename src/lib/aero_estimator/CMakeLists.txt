# SPDX-License-Identifier: BSD-3-Clause
# Online estimate of the MPC's aerodynamic parameter c_z from the accelerometer (paper Sec. IV-C),
# its local slope dc_z/dalpha (the MPC's kappa), and the low-speed disturbance the c_z V^2 model
# cannot carry (hover in wind).
apflight_library(NAME aero_estimator SOURCES cz_estimator.cpp cz_slope_estimator.cpp low_speed_disturbance.cpp DEPENDS Eigen3::Eigen)
apflight_test(NAME aero_estimator SOURCES test/cz_estimator_test.cpp test/cz_slope_estimator_test.cpp test/low_speed_disturbance_test.cpp
  DEPENDS apflight::aero_estimator)
apflight_benchmark(SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench/aero_estimator_bench.cpp DEPENDS apflight::aero_estimator)
