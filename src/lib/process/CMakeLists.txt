# SPDX-License-Identifier: BSD-3-Clause
# Running a helper program with an argument vector (posix_spawnp, no shell).
apflight_library(NAME process SOURCES run_process.cpp)
apflight_test(NAME process SOURCES test/run_process_test.cpp DEPENDS apflight::process)
