# SPDX-License-Identifier: BSD-3-Clause
# Aerodynamic-prior-free MPC: prediction model with RK4 sensitivities, SQP-RTI on the Riccati IPM.
apflight_library(NAME mpc SOURCES tailsitter_model.cpp tailsitter_mpc.cpp trajectory_reference.cpp kappa_curve.cpp
                 DEPENDS Eigen3::Eigen apflight::qp apflight::flatness apflight::trajectory)
apflight_test(NAME mpc_model SOURCES test/tailsitter_model_test.cpp DEPENDS apflight::mpc)
apflight_test(NAME mpc SOURCES test/tailsitter_mpc_test.cpp DEPENDS apflight::mpc)
apflight_test(NAME mpc_kappa_curve SOURCES test/kappa_curve_test.cpp DEPENDS apflight::mpc)
apflight_benchmark(SOURCES bench/tailsitter_mpc_bench.cpp DEPENDS apflight::mpc apflight::planner)
# Set-up tool: records realistic QPs (see tools/record_qps.cpp); not part of the flight build.
add_executable(mpc_record_qps tools/record_qps.cpp)
target_link_libraries(mpc_record_qps PRIVATE apflight_build_flags apflight::mpc)
