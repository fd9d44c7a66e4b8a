# SPDX-License-Identifier: BSD-3-Clause
# The installable image of a companion board (CONFIG_BOARD_PACKAGE): a Debian package and a
# tarball of the same tree (extract with `tar -xzf apflight-*.tar.gz -C /` where there is no
# dpkg). Contents: /usr/bin/apflight, the board's parameters as /etc/apflight/params.yaml, the
# DDS configuration under /etc/apflight/dds (from config/dds when the tree has it) and the
# systemd unit that starts the stack at boot with its real-time limits.
#   cmake --build <build> --target package     (make <board> does this)
if(NOT CONFIG_BOARD_PACKAGE)
  return()
endif()

# The image holds the flight binary only: installing it must not wait for every test target.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(APFLIGHT_DDS_CONFIG_DIR "${CMAKE_SOURCE_DIR}/config/dds" CACHE PATH
    "DDS configuration shipped in the image as /etc/apflight/dds")
install(TARGETS apflight RUNTIME DESTINATION usr/bin)
install(FILES ${CMAKE_SOURCE_DIR}/${CONFIG_BOARD_PARAMS} DESTINATION etc/apflight RENAME params.yaml)
install(FILES ${CMAKE_SOURCE_DIR}/boards/companion/systemd/apflight.service DESTINATION lib/systemd/system)
set(_conffiles "/etc/apflight/params.yaml\n")
if(IS_DIRECTORY ${APFLIGHT_DDS_CONFIG_DIR})
  install(DIRECTORY ${APFLIGHT_DDS_CONFIG_DIR}/ DESTINATION etc/apflight/dds)
  file(GLOB_RECURSE _dds_files RELATIVE ${APFLIGHT_DDS_CONFIG_DIR} CONFIGURE_DEPENDS ${APFLIGHT_DDS_CONFIG_DIR}/*)
  foreach(f ${_dds_files})
    string(APPEND _conffiles "/etc/apflight/dds/${f}\n")
  endforeach()
else()
  message(STATUS "apflight package: no ${APFLIGHT_DDS_CONFIG_DIR}; the image ships no DDS configuration")
endif()
file(WRITE ${CMAKE_BINARY_DIR}/package/conffiles "${_conffiles}")

if(CONFIG_BOARD_ARCH STREQUAL "aarch64")
  set(_deb_arch arm64)
elseif(CONFIG_BOARD_ARCH STREQUAL "x86_64")
  set(_deb_arch amd64)
else()
  message(FATAL_ERROR "apflight package: no Debian architecture for ${CONFIG_BOARD_ARCH}")
endif()

set(CPACK_GENERATOR DEB TGZ)
set(CPACK_PACKAGE_NAME apflight)
set(CPACK_PACKAGE_VENDOR "apflight")
set(CPACK_PACKAGE_CONTACT "apflight maintainers <apflight@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "apflight flight stack for tail-sitter UAVs (${CONFIG_BOARD_NAME})")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX "/")
set(CPACK_SYSTEM_NAME ${CONFIG_BOARD_NAME})
set(CPACK_PACKAGE_FILE_NAME "apflight-${PROJECT_VERSION}-${CONFIG_BOARD_NAME}")
set(CPACK_INCLUDE_TOPLEVEL_DIRECTORY OFF)  # the tarball extracts straight onto /
set(CPACK_DEBIAN_FILE_NAME "apflight_${PROJECT_VERSION}_${_deb_arch}.deb")
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${_deb_arch})
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# SUNDIALS and yaml-cpp are linked statically: the flight binary needs libc and libstdc++.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6 (>= 2.36), libstdc++6 (>= 12), libgcc-s1 (>= 3.0)")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_BINARY_DIR}/package/conffiles
    ${CMAKE_SOURCE_DIR}/boards/companion/systemd/postinst
    ${CMAKE_SOURCE_DIR}/boards/companion/systemd/prerm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)

if(APFLIGHT_BUILD_TESTS)
  # The image itself: builds it with cpack, lists it with dpkg-deb -c, checks the binary's
  # architecture with `file`.
  add_test(NAME package_contents
    COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check_package.sh ${CMAKE_BINARY_DIR} ${_deb_arch}
            ${CONFIG_BOARD_ARCH} ${APFLIGHT_DDS_CONFIG_DIR})
  set_tests_properties(package_contents PROPERTIES TIMEOUT 300 LABELS package)
endif()
