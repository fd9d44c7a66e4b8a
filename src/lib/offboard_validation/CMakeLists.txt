# SPDX-License-Identifier: BSD-3-Clause
# Validation of offboard commands and trajectory uploads (pure functions; fuzzable).
apflight_library(NAME offboard_validation SOURCES offboard_validation.cpp)
apflight_test(NAME offboard_validation SOURCES test/offboard_validation_test.cpp
  DEPENDS apflight::offboard_validation apflight::trajectory)
apflight_fuzz(NAME offboard_validation SOURCES fuzz/offboard_validation_fuzz.cpp
  DEPENDS apflight::offboard_validation)
