# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME estimator SOURCES estimator.cpp DEPENDS apflight::ekf apflight::aero_estimator apflight::wind_estimator apflight::work_queue_options)
