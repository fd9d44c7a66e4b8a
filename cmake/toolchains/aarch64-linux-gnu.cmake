# SPDX-License-Identifier: BSD-3-Clause
# Cross-compiling for aarch64 Linux with Debian's g++-aarch64-linux-gnu (tools/setup.d/cross.sh).
# The arm64 -dev packages are multiarch (/usr/lib/aarch64-linux-gnu, found through
# CMAKE_LIBRARY_ARCHITECTURE); header-only ones are arch-independent. SUNDIALS and yaml-cpp
# come from the build-local sysroot that setup unpacks (tools/setup.d/cross.sh says why). Host tools (python generators, kconfig) run on the host.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)

# Target programs (tests, gtest discovery) run under qemu-user. Plain qemu-aarch64: with the
# arm64 multiarch libc installed, `qemu-aarch64 -L /usr/aarch64-linux-gnu` mixes the cross
# sysroot's loader with the multiarch libc and hangs in pthread_create.
find_program(APFLIGHT_QEMU_AARCH64 qemu-aarch64)
if(APFLIGHT_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${APFLIGHT_QEMU_AARCH64})
endif()

get_filename_component(_apflight_src "${CMAKE_CURRENT_LIST_DIR}/../.." ABSOLUTE)
set(APFLIGHT_CROSS_SYSROOT "${_apflight_src}/build/deps_aarch64/sysroot/usr")
list(APPEND CMAKE_PREFIX_PATH "${APFLIGHT_CROSS_SYSROOT}")
set(APFLIGHT_SUNDIALS_ROOT "${APFLIGHT_CROSS_SYSROOT}" CACHE PATH "SUNDIALS sysroot (usr/)")
