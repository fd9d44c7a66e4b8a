# SPDX-License-Identifier: BSD-3-Clause
# The simulated flight battery: a LiPo pack and the rotors' electrical power (pure, no topics).
apflight_library(NAME battery SOURCES battery.cpp)
target_include_directories(apflight_battery PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
apflight_test(NAME battery SOURCES test/battery_test.cpp DEPENDS apflight::battery)
