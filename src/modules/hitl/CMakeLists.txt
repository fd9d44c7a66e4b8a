# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME hitl SOURCES hitl_module.cpp sensor_topics.cpp
  DEPENDS apflight::hitl apflight::dshot apflight::geo)
if(CONFIG_MODULES_HITL)
  apflight_test(NAME hitl_module SOURCES test/sensor_topics_test.cpp sensor_topics.cpp
    DEPENDS apflight::hitl apflight_core)
endif()
