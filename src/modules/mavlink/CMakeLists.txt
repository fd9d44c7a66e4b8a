# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME mavlink SOURCES mavlink_module.cpp vehicle_view.cpp
  DEPENDS apflight::mavlink apflight::vehicle_params apflight::trajectory_msg)
