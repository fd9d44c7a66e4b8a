# OCP-structured QP: data, Riccati interior-point solver, problem files.
apflight_library(NAME qp SOURCES ocp_qp_io.cpp DEPENDS Eigen3::Eigen)
apflight_test(NAME qp SOURCES test/riccati_ipm_test.cpp test/ocp_qp_io_test.cpp DEPENDS apflight::qp)
apflight_benchmark(SOURCES bench/riccati_ipm_bench.cpp DEPENDS apflight::qp)
if(APFLIGHT_BUILD_BENCHMARKS)
  target_compile_definitions(apflight_bench PRIVATE
    APFLIGHT_QP_BENCH_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/bench/data")
endif()
