# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME logger SOURCES logger.cpp ring_sink.cpp DEPENDS apflight::ulog)
if(CONFIG_MODULES_LOGGER)
  apflight_test(NAME logger SOURCES test/logger_test.cpp DEPENDS apflight_module_logger apflight::ulog nlohmann_json::nlohmann_json apflight_test_support)
endif()
