# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME mpc SOURCES mpc_module.cpp
  DEPENDS apflight::mpc apflight::aero_estimator apflight::flatness apflight::trajectory apflight::trajectory_msg apflight::vehicle_params)
