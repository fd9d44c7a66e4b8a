# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME dds_bridge SOURCES dds_bridge.cpp
  DEPENDS apflight::dds_topics apflight::offboard_validation)
