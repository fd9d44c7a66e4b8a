# SPDX-License-Identifier: BSD-3-Clause
# Wind for the SITL plant: constant + 1-cosine gusts + Dryden turbulence (MIL-F-8785C).
apflight_library(NAME wind SOURCES dryden.cpp wind_model.cpp DEPENDS Eigen3::Eigen)
apflight_test(NAME wind SOURCES test/wind_model_test.cpp DEPENDS apflight::wind apflight_test_support)
apflight_benchmark(SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench/wind_bench.cpp DEPENDS apflight::wind)
