# SPDX-License-Identifier: BSD-3-Clause
# Third-party dependencies, all from Debian packages (tools/setup.sh installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
# Cross builds: yaml-cpp's static library from the build-local sysroot (tools/setup.d/cross.sh),
# so the flight binary needs nothing on the board beyond libc and libstdc++.
if(CMAKE_CROSSCOMPILING AND APFLIGHT_CROSS_SYSROOT AND EXISTS "${APFLIGHT_CROSS_SYSROOT}/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libyaml-cpp.a")
  set_target_properties(yaml-cpp PROPERTIES
    IMPORTED_LOCATION_NONE "${APFLIGHT_CROSS_SYSROOT}/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libyaml-cpp.a"
    IMPORTED_SONAME_NONE "")
endif()
find_package(CLI11 REQUIRED)
# DDS offboard link: Cyclone DDS (C API) and its IDL compiler.
find_package(CycloneDDS 0.10 REQUIRED)
find_program(APFLIGHT_IDLC idlc REQUIRED)
if(APFLIGHT_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(APFLIGHT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Debian's python3-kconfiglib and python3-matplotlib live in the system interpreter,
# which may differ from a python3 earlier on PATH (e.g. pyenv).
if(EXISTS /usr/bin/python3)
  set(APFLIGHT_PYTHON /usr/bin/python3)
else()
  set(APFLIGHT_PYTHON ${Python3_EXECUTABLE})
endif()

# SUNDIALS CVODE + serial N_Vector as static libraries from the project-local sysroot
# unpacked by tools/setup.sh (see there for why not libsundials-dev itself).
set(APFLIGHT_SUNDIALS_ROOT "${CMAKE_SOURCE_DIR}/build/deps/sundials/usr" CACHE PATH "SUNDIALS sysroot (usr/)")
if(CMAKE_CROSSCOMPILING AND CMAKE_LIBRARY_ARCHITECTURE)
  set(_sundials_arch ${CMAKE_LIBRARY_ARCHITECTURE})
else()
  set(_sundials_arch x86_64-linux-gnu)
endif()
find_library(APFLIGHT_SUNDIALS_CVODE libsundials_cvode.a PATHS ${APFLIGHT_SUNDIALS_ROOT}/lib/${_sundials_arch} NO_DEFAULT_PATH)
find_library(APFLIGHT_SUNDIALS_NVECSERIAL libsundials_nvecserial.a PATHS ${APFLIGHT_SUNDIALS_ROOT}/lib/${_sundials_arch} NO_DEFAULT_PATH)
if(NOT APFLIGHT_SUNDIALS_CVODE OR NOT APFLIGHT_SUNDIALS_NVECSERIAL)
  message(FATAL_ERROR "SUNDIALS not found under ${APFLIGHT_SUNDIALS_ROOT}: run tools/setup.sh")
endif()
add_library(apflight_sundials INTERFACE)
target_include_directories(apflight_sundials SYSTEM INTERFACE ${APFLIGHT_SUNDIALS_ROOT}/include)
target_link_libraries(apflight_sundials INTERFACE ${APFLIGHT_SUNDIALS_CVODE} ${APFLIGHT_SUNDIALS_NVECSERIAL} m)
add_library(SUNDIALS::cvode ALIAS apflight_sundials)
