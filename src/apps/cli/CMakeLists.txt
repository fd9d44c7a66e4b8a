# SPDX-License-Identifier: BSD-3-Clause
# The parsing and exit-status convention every apflight command line shares.
add_library(apflight_cli INTERFACE)
target_include_directories(apflight_cli INTERFACE ${CMAKE_SOURCE_DIR}/src/apps)
target_link_libraries(apflight_cli INTERFACE CLI11::CLI11)
add_library(apflight::cli ALIAS apflight_cli)
