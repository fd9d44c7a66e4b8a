# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME time SOURCES clock.cpp)
apflight_test(NAME clock SOURCES test/clock_test.cpp DEPENDS apflight::time)
