# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME hitl SOURCES hitl_module.cpp sensor_topics.cpp
  DEPENDS apflight::hitl apflight::dshot apflight::geo)
