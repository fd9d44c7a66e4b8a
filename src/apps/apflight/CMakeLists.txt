# SPDX-License-Identifier: BSD-3-Clause
# The flight binary for companion boards (threaded, real-time work queues).
add_executable(apflight main.cpp)
target_link_libraries(apflight PRIVATE apflight_modules apflight::work_queue_options apflight::cli)
target_compile_definitions(apflight PRIVATE APFLIGHT_DEFAULT_PARAMS="${CMAKE_SOURCE_DIR}/${CONFIG_BOARD_PARAMS}")
set_target_properties(apflight PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
