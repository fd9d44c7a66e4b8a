# SPDX-License-Identifier: BSD-3-Clause
# OCP-structured QP: data, Riccati interior-point solver, problem files.
apflight_library(NAME qp SOURCES ocp_qp_io.cpp DEPENDS Eigen3::Eigen)
apflight_test(NAME qp SOURCES test/riccati_ipm_test.cpp test/ocp_qp_io_test.cpp
              test/recorded_qp_test.cpp DEPENDS apflight::qp)
if(TARGET test_qp)
  target_compile_definitions(test_qp PRIVATE APFLIGHT_QP_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/bench/data")
endif()
apflight_benchmark(SOURCES bench/riccati_ipm_bench.cpp DEPENDS apflight::qp)
if(APFLIGHT_BUILD_BENCHMARKS)
  target_compile_definitions(apflight_bench PRIVATE
    APFLIGHT_QP_BENCH_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/bench/data")
endif()
# Set-up tool: stores the reference solution in recorded QP files (tools/qp_reference.cpp).
add_executable(qp_reference tools/qp_reference.cpp)
target_link_libraries(qp_reference PRIVATE apflight_build_flags apflight::qp)
