# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME lbfgs SOURCES lbfgs.cpp DEPENDS Eigen3::Eigen)
apflight_test(NAME lbfgs SOURCES test/lbfgs_test.cpp DEPENDS apflight::lbfgs)
apflight_benchmark(SOURCES bench/lbfgs_bench.cpp DEPENDS apflight::lbfgs)
