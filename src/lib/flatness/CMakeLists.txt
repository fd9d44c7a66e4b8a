# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME flatness DEPENDS Eigen3::Eigen)
apflight_test(NAME flatness SOURCES test/flatness_test.cpp DEPENDS apflight::flatness)
apflight_benchmark(SOURCES bench/flatness_bench.cpp DEPENDS apflight::flatness)
