# SPDX-License-Identifier: BSD-3-Clause
add_executable(apflight_ulog_tool main.cpp)
target_link_libraries(apflight_ulog_tool PRIVATE apflight::ulog apflight::cli apflight_build_flags)
set_target_properties(apflight_ulog_tool PROPERTIES OUTPUT_NAME apflight-ulog RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
