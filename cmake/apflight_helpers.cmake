# The small set of functions every library, module, test and benchmark registers with.
#
#   apflight_library(NAME <n> [SOURCES ...] [DEPENDS ...])   -> target apflight_<n>, alias apflight::<n>
#   apflight_module(NAME <n> SOURCES ... [DEPENDS ...])      -> built when Kconfig selects MODULES_<N>
#   apflight_test(NAME <n> SOURCES ... [DEPENDS ...] [LABELS ...] [TIMEOUT s])
#   apflight_benchmark(SOURCES ... [DEPENDS ...])            -> linked into the one apflight_bench binary
#
# Include paths: src/lib (so "flatness/flatness.hpp"), src/modules, and the generated headers.

add_library(apflight_build_flags INTERFACE)
target_compile_options(apflight_build_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(APFLIGHT_WERROR)
  target_compile_options(apflight_build_flags INTERFACE -Werror)
endif()
target_include_directories(apflight_build_flags INTERFACE
  ${CMAKE_SOURCE_DIR}/src/lib ${CMAKE_SOURCE_DIR}/src/modules ${CMAKE_SOURCE_DIR} ${APFLIGHT_GENERATED_DIR})
target_compile_options(apflight_build_flags INTERFACE ${APFLIGHT_BOARD_CXX_FLAGS})

function(apflight_library)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPENDS" ${ARGN})
  set(tgt apflight_${A_NAME})
  if(A_SOURCES)
    add_library(${tgt} STATIC ${A_SOURCES})
    target_link_libraries(${tgt} PUBLIC apflight_build_flags ${A_DEPENDS})
  else()
    add_library(${tgt} INTERFACE)
    target_link_libraries(${tgt} INTERFACE apflight_build_flags ${A_DEPENDS})
  endif()
  add_library(apflight::${A_NAME} ALIAS ${tgt})
endfunction()

# A module is a thin layer wiring a library to topics and a work queue. It is built only
# when the board's Kconfig selects CONFIG_MODULES_<NAME>; selected modules are linked into
# the flight binaries and started from the generated module table.
function(apflight_module)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPENDS" ${ARGN})
  string(TOUPPER ${A_NAME} upper)
  if(NOT CONFIG_MODULES_${upper})
    return()
  endif()
  set(tgt apflight_module_${A_NAME})
  add_library(${tgt} STATIC ${A_SOURCES})
  target_link_libraries(${tgt} PUBLIC apflight_build_flags apflight_core ${A_DEPENDS})
  set_property(GLOBAL APPEND PROPERTY APFLIGHT_MODULES ${A_NAME})
endfunction()

function(apflight_test)
  cmake_parse_arguments(A "" "NAME;TIMEOUT" "SOURCES;DEPENDS;LABELS" ${ARGN})
  if(NOT APFLIGHT_BUILD_TESTS)
    return()
  endif()
  set(tgt test_${A_NAME})
  add_executable(${tgt} ${A_SOURCES})
  target_link_libraries(${tgt} PRIVATE apflight_build_flags ${A_DEPENDS} GTest::gtest GTest::gmock GTest::gtest_main)
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 120)
  endif()
  gtest_discover_tests(${tgt} DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    PROPERTIES TIMEOUT ${A_TIMEOUT} LABELS "${A_NAME};${A_LABELS}"
    ENVIRONMENT "APFLIGHT_SOURCE_DIR=${CMAKE_SOURCE_DIR};APFLIGHT_BUILD_DIR=${CMAKE_BINARY_DIR}")
endfunction()

if(APFLIGHT_BUILD_BENCHMARKS)
  add_executable(apflight_bench ${CMAKE_SOURCE_DIR}/tests/bench_main.cpp)
  target_link_libraries(apflight_bench PRIVATE apflight_build_flags benchmark::benchmark)
endif()

function(apflight_benchmark)
  cmake_parse_arguments(A "" "" "SOURCES;DEPENDS" ${ARGN})
  if(NOT APFLIGHT_BUILD_BENCHMARKS)
    return()
  endif()
  target_sources(apflight_bench PRIVATE ${A_SOURCES})
  target_link_libraries(apflight_bench PRIVATE ${A_DEPENDS})
endfunction()

function(apflight_finalize_benchmarks)
endfunction()

# Adds every child folder that has a CMakeLists.txt, in sorted order, the ones named in
# ARGN first (others depend on them). APFLIGHT_ONLY (development aid for working on one
# part while the rest of the tree is mid-edit) restricts this to the listed folders
# (paths relative to the source tree, e.g. "src/lib/qp;sitl/plant") plus the core.
set(APFLIGHT_ONLY "" CACHE STRING "Development: only build these folders besides the core")
set(APFLIGHT_CORE_DIRS src/lib/bus src/lib/time src/lib/work_queue src/lib/param src/lib/ulog)
function(apflight_add_subdirs)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  set(ordered ${ARGN})
  foreach(child ${children})
    if(NOT child IN_LIST ordered)
      list(APPEND ordered ${child})
    endif()
  endforeach()
  foreach(child ${ordered})
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      continue()
    endif()
    file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${child})
    if(APFLIGHT_ONLY AND NOT rel IN_LIST APFLIGHT_ONLY AND NOT rel IN_LIST APFLIGHT_CORE_DIRS)
      continue()
    endif()
    add_subdirectory(${child})
  endforeach()
endfunction()
