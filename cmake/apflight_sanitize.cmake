# SPDX-License-Identifier: BSD-3-Clause
# Sanitizer and fuzzing build. One clang tree (build/sanitize, `make test-sanitize`, `make fuzz`)
# serves both: every target is compiled with ASan + UBSan and libFuzzer's coverage
# instrumentation; the test suite runs in it, and the fuzz targets link libFuzzer.
#
#   apflight_fuzz(NAME <n> SOURCES ... [DEPENDS ...] [CORPUS dir])
#     -> executable fuzz/fuzz_<n> defining LLVMFuzzerTestOneInput. CORPUS (default
#        fuzz/corpus/<n> next to the calling CMakeLists.txt) is the committed seed corpus.
#        Every build registers the ctest fuzz_corpus_<n>, which runs each seed once: with
#        libFuzzer in the sanitizer tree, with a plain replay driver (tests/support) elsewhere,
#        so the seeds are regression tests in `make test` too. `make fuzz` fuzzes every
#        target for FUZZ_SECONDS (tools/run_fuzz.sh reads fuzz_targets.txt).
option(APFLIGHT_SANITIZE "Build with ASan + UBSan (clang); fuzz targets link libFuzzer" OFF)

if(APFLIGHT_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "APFLIGHT_SANITIZE needs clang (configure with CC=clang CXX=clang++)")
  endif()
  # Everything, not only apflight_build_flags users: generated tables and third-party headers
  # instantiated in our code are checked too. No recovery: the first report fails the test.
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

set(APFLIGHT_FUZZ_LIST ${CMAKE_BINARY_DIR}/fuzz_targets.txt)
file(WRITE ${APFLIGHT_FUZZ_LIST} "")
add_custom_target(fuzz_targets)

function(apflight_fuzz)
  cmake_parse_arguments(A "" "NAME;CORPUS" "SOURCES;DEPENDS" ${ARGN})
  if(NOT A_CORPUS)
    set(A_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${A_NAME})
  endif()
  if(NOT IS_DIRECTORY ${A_CORPUS})
    message(FATAL_ERROR "apflight_fuzz(${A_NAME}): seed corpus ${A_CORPUS} missing")
  endif()
  set(tgt fuzz_${A_NAME})
  add_executable(${tgt} ${A_SOURCES})
  target_link_libraries(${tgt} PRIVATE apflight_build_flags ${A_DEPENDS})
  set_target_properties(${tgt} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  if(APFLIGHT_SANITIZE)
    target_link_options(${tgt} PRIVATE -fsanitize=fuzzer)
    set(replay_args -runs=0)
  else()
    target_sources(${tgt} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support/fuzz_replay_main.cpp)
    set(replay_args "")
  endif()
  add_dependencies(fuzz_targets ${tgt})
  file(APPEND ${APFLIGHT_FUZZ_LIST} "${A_NAME} ${A_CORPUS}\n")
  if(APFLIGHT_BUILD_TESTS)
    add_test(NAME fuzz_corpus_${A_NAME} COMMAND ${tgt} ${replay_args} ${A_CORPUS})
    set_tests_properties(fuzz_corpus_${A_NAME} PROPERTIES TIMEOUT 120 LABELS fuzz)
  endif()
endfunction()
