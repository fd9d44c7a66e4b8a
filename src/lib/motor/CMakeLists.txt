# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME motor)
apflight_test(NAME motor SOURCES test/motor_curve_test.cpp DEPENDS apflight::motor)
