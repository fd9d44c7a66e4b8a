# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME commander SOURCES commander.cpp battery_warning.cpp DEPENDS Eigen3::Eigen)
apflight_test(NAME commander SOURCES test/commander_test.cpp test/battery_warning_test.cpp
  DEPENDS apflight::commander)
