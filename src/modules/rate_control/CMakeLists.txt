# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME rate_control SOURCES rate_control_module.cpp
  DEPENDS apflight::rate_control apflight::mixer apflight::vehicle_params apflight::work_queue_options)
