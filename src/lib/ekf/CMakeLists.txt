# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME ekf SOURCES ekf.cpp ekf_models.cpp DEPENDS Eigen3::Eigen)
apflight_test(NAME ekf_models SOURCES test/ekf_models_test.cpp DEPENDS apflight::ekf)
apflight_test(NAME ekf SOURCES test/ekf_test.cpp test/truth_sim.cpp DEPENDS apflight::ekf TIMEOUT 300)
apflight_benchmark(SOURCES bench/ekf_bench.cpp test/truth_sim.cpp DEPENDS apflight::ekf)
