# SPDX-License-Identifier: BSD-3-Clause
# trajectory message <-> PolyTrajectory glue (not a module: used by modules, SITL and DDS), and the
# mission trajectory the controller modules share.
apflight_library(NAME trajectory_msg SOURCES trajectory_msg.cpp mission_trajectory.cpp mission_text.cpp DEPENDS apflight::trajectory apflight::bus apflight::time)
apflight_test(NAME trajectory_msg SOURCES test/mission_trajectory_test.cpp DEPENDS apflight::trajectory_msg)
