# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME minco SOURCES banded_lu.cpp minco_s4.cpp DEPENDS apflight::trajectory Eigen3::Eigen)
apflight_test(NAME minco SOURCES test/minco_test.cpp DEPENDS apflight::minco)
apflight_benchmark(SOURCES bench/minco_bench.cpp DEPENDS apflight::minco)
