# SPDX-License-Identifier: BSD-3-Clause
# A seeded family of physically consistent tail-sitters written as airframe files
# (sitl/airframes/README.md, "Airframe family"); the generator of apflight-airframe.
apflight_library(NAME airframe_family
  SOURCES wing_coefficients.cpp family.cpp airframe_yaml.cpp
  DEPENDS apflight::aero)
apflight_test(NAME airframe_family
  SOURCES test/wing_coefficients_test.cpp test/family_test.cpp
  DEPENDS apflight::airframe_family apflight::aero)
