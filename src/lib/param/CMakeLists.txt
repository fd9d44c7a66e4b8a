# SPDX-License-Identifier: BSD-3-Clause
add_library(apflight_param STATIC param.cpp ${APFLIGHT_GENERATED_DIR}/apflight/param/param_table.cpp)
add_dependencies(apflight_param apflight_param_gen)
target_link_libraries(apflight_param PUBLIC apflight_build_flags PRIVATE yaml-cpp)
add_library(apflight::param ALIAS apflight_param)
apflight_test(NAME param SOURCES test/param_test.cpp DEPENDS apflight::param)
apflight_fuzz(NAME param_file SOURCES fuzz/param_file_fuzz.cpp DEPENDS apflight::param)
