# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME rate_control
  SOURCES rate_controller.cpp moment_observer.cpp thrust_controller.cpp hover_controller.cpp
  DEPENDS Eigen3::Eigen apflight::mixer)
apflight_test(NAME rate_control
  SOURCES test/low_pass_test.cpp test/rate_controller_test.cpp test/thrust_controller_test.cpp
          test/hover_controller_test.cpp test/inner_loop_test.cpp test/moment_observer_test.cpp
  DEPENDS apflight::rate_control)
apflight_benchmark(SOURCES bench/rate_control_bench.cpp DEPENDS apflight::rate_control)
