# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME baseline_control SOURCES baseline_control_module.cpp
  DEPENDS apflight::cascaded_pid apflight::hf_mpc apflight::linear_transition apflight::aero apflight::trajectory
          apflight::trajectory_msg apflight::vehicle_params)
