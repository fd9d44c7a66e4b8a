# SPDX-License-Identifier: BSD-3-Clause
# Flatness map with the angle of attack solved from a full aerodynamic model (prior-based baselines).
apflight_library(NAME model_flatness SOURCES model_flatness.cpp
                 DEPENDS Eigen3::Eigen apflight::flatness apflight::aero)
apflight_test(NAME model_flatness SOURCES test/model_flatness_test.cpp DEPENDS apflight::model_flatness)
