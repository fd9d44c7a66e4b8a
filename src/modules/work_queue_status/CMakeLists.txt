# SPDX-License-Identifier: BSD-3-Clause
apflight_module(NAME work_queue_status SOURCES work_queue_status_module.cpp)
# The board's WQ_* parameters as work-queue thread options and the status table as JSON (used
# by the flight binaries).
apflight_library(NAME work_queue_options SOURCES thread_options.cpp status_json.cpp
  DEPENDS apflight::work_queue apflight::param nlohmann_json::nlohmann_json)
if(CONFIG_MODULES_WORK_QUEUE_STATUS)
  apflight_test(NAME work_queue_status SOURCES test/work_queue_status_test.cpp
    DEPENDS apflight_modules apflight::work_queue_options)
endif()
