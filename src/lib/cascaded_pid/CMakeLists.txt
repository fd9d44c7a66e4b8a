# SPDX-License-Identifier: BSD-3-Clause
# Flatness-based cascaded PID baseline (prior-based: alpha from the true airframe model).
apflight_library(NAME cascaded_pid SOURCES cascaded_pid.cpp
                 DEPENDS Eigen3::Eigen apflight::model_flatness)
apflight_test(NAME cascaded_pid SOURCES test/cascaded_pid_test.cpp DEPENDS apflight::cascaded_pid)
