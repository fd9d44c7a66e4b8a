# SPDX-License-Identifier: BSD-3-Clause
# Resolve the board's Kconfig selection into CONFIG_* CMake variables.
set(APFLIGHT_BOARD_CONF ${CMAKE_SOURCE_DIR}/boards/${APFLIGHT_BOARD}.conf)
if(NOT EXISTS ${APFLIGHT_BOARD_CONF})
  message(FATAL_ERROR "Unknown board '${APFLIGHT_BOARD}': ${APFLIGHT_BOARD_CONF} does not exist")
endif()
file(GLOB_RECURSE _kconfig_files ${CMAKE_SOURCE_DIR}/Kconfig ${CMAKE_SOURCE_DIR}/src/modules/*/Kconfig)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${APFLIGHT_BOARD_CONF} ${_kconfig_files})
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env srctree=${CMAKE_SOURCE_DIR}
          ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/kconfig_board.py
          ${CMAKE_SOURCE_DIR}/Kconfig ${APFLIGHT_BOARD_CONF}
          ${CMAKE_BINARY_DIR}/board_config.cmake ${CMAKE_BINARY_DIR}/board.config
  RESULT_VARIABLE _kconfig_rc)
if(NOT _kconfig_rc EQUAL 0)
  message(FATAL_ERROR "Kconfig resolution of ${APFLIGHT_BOARD_CONF} failed")
endif()
include(${CMAKE_BINARY_DIR}/board_config.cmake)
separate_arguments(APFLIGHT_BOARD_CXX_FLAGS UNIX_COMMAND "${CONFIG_BOARD_CXX_FLAGS}")
message(STATUS "apflight board: ${CONFIG_BOARD_NAME} (${CONFIG_BOARD_ARCH})")
