# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME px4_convert SOURCES px4_convert.cpp DEPENDS apflight::geo apflight::bus Eigen3::Eigen)
apflight_module(NAME px4_topics SOURCES px4_topics_module.cpp DEPENDS apflight::px4_convert apflight::vehicle_params)
apflight_test(NAME px4_convert SOURCES test/px4_convert_test.cpp DEPENDS apflight::px4_convert)
