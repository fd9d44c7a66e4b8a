# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME mixer SOURCES mixer.cpp DEPENDS Eigen3::Eigen)
apflight_test(NAME mixer SOURCES test/mixer_test.cpp DEPENDS apflight::mixer)
apflight_benchmark(SOURCES bench/mixer_bench.cpp DEPENDS apflight::mixer)
