# SPDX-License-Identifier: BSD-3-Clause
# Local NED <-> WGS84 about a reference point (azimuthal equidistant projection).
apflight_library(NAME geo SOURCES local_projection.cpp)
apflight_test(NAME geo SOURCES test/local_projection_test.cpp DEPENDS apflight::geo)
