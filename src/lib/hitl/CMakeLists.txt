# SPDX-License-Identifier: BSD-3-Clause
# Hardware in the loop: the link (serial or UDP) both ends speak, the HIL_ACTUATOR_CONTROLS
# encoding of the DShot values, the sensor stream's gap monitor and the link budget. No topics,
# no threads.
apflight_library(NAME hitl SOURCES hil_link.cpp hil_actuators.cpp sample_gap_monitor.cpp
  hil_budget.cpp hil_sensors.cpp DEPENDS apflight::mavlink apflight::geo Eigen3::Eigen)
apflight_test(NAME hitl SOURCES test/hil_link_test.cpp test/hil_actuators_test.cpp
  test/sample_gap_monitor_test.cpp test/hil_budget_test.cpp test/hil_sensors_test.cpp
  DEPENDS apflight::hitl apflight::dshot apflight_test_support)
