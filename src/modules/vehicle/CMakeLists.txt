# SPDX-License-Identifier: BSD-3-Clause
# Airframe parameters (VEH_*) shared by the control modules; no module of its own.
apflight_library(NAME vehicle_params DEPENDS apflight::param apflight::motor Eigen3::Eigen)
