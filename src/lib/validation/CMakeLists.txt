# SPDX-License-Identifier: BSD-3-Clause
# The finite / positive / non-negative checks every configuration validator uses (header only).
apflight_library(NAME validation DEPENDS Eigen3::Eigen)
apflight_test(NAME validation SOURCES test/checks_test.cpp DEPENDS apflight::validation)
