# SPDX-License-Identifier: BSD-3-Clause
apflight_library(NAME ulog SOURCES ulog_writer.cpp ulog_reader.cpp)
apflight_test(NAME ulog SOURCES test/ulog_test.cpp DEPENDS apflight::ulog apflight::bus nlohmann_json::nlohmann_json apflight_test_support)
apflight_fuzz(NAME ulog_reader SOURCES fuzz/ulog_reader_fuzz.cpp DEPENDS apflight::ulog)
