# SPDX-License-Identifier: BSD-3-Clause
# Onboard horizontal wind from the lateral specific force (the slip ball) and an optional pitot.
apflight_library(NAME wind_estimator SOURCES wind_estimator.cpp DEPENDS Eigen3::Eigen)
apflight_test(NAME wind_estimator SOURCES test/wind_estimator_test.cpp DEPENDS apflight::wind_estimator)
apflight_benchmark(SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench/wind_estimator_bench.cpp DEPENDS apflight::wind_estimator)
