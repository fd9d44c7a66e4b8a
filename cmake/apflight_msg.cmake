# SPDX-License-Identifier: BSD-3-Clause
# Message generation: msg/*.msg -> C++ headers, the topic table, ULog formats and OMG IDL.
set(APFLIGHT_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
file(GLOB APFLIGHT_MSG_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/msg/*.msg)
list(SORT APFLIGHT_MSG_FILES)
set(_msg_gen ${CMAKE_SOURCE_DIR}/tools/msg_gen.py)
set(APFLIGHT_MSG_OUTPUTS ${APFLIGHT_GENERATED_DIR}/apflight/msg/topics.hpp ${APFLIGHT_GENERATED_DIR}/apflight/msg/topics.cpp
  ${APFLIGHT_GENERATED_DIR}/apflight/msg/all_finite.hpp)
foreach(f ${APFLIGHT_MSG_FILES})
  get_filename_component(n ${f} NAME_WE)
  list(APPEND APFLIGHT_MSG_OUTPUTS ${APFLIGHT_GENERATED_DIR}/apflight/msg/${n}.hpp ${APFLIGHT_GENERATED_DIR}/idl/${n}.idl)
endforeach()
if(APFLIGHT_MSG_FILES)
  add_custom_command(
    OUTPUT ${APFLIGHT_MSG_OUTPUTS}
    COMMAND ${APFLIGHT_PYTHON} ${_msg_gen} --out ${APFLIGHT_GENERATED_DIR} ${APFLIGHT_MSG_FILES}
    DEPENDS ${_msg_gen} ${APFLIGHT_MSG_FILES}
    COMMENT "Generating message headers, topic table and IDL"
    VERBATIM)
  add_custom_target(apflight_msg_gen DEPENDS ${APFLIGHT_MSG_OUTPUTS})
endif()

# Parameter generation: every module.yaml under src/modules and sitl -> the parameter table, and
# the parameter reference (as PX4's is) into the build tree: `make param-docs` copies it to
# docs/parameters.md, and ctest docs_parameters fails while the checked-in copy differs from it.
file(GLOB APFLIGHT_PARAM_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/modules/*/module.yaml ${CMAKE_SOURCE_DIR}/sitl/*/module.yaml)
list(SORT APFLIGHT_PARAM_FILES)
set(APFLIGHT_PARAM_DOC ${CMAKE_BINARY_DIR}/docs/parameters.md)
set(APFLIGHT_PARAM_OUTPUTS ${APFLIGHT_GENERATED_DIR}/apflight/param/param_table.hpp ${APFLIGHT_GENERATED_DIR}/apflight/param/param_table.cpp
  ${APFLIGHT_PARAM_DOC})
add_custom_command(
  OUTPUT ${APFLIGHT_PARAM_OUTPUTS}
  COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/param_gen.py --out ${APFLIGHT_GENERATED_DIR}
          --markdown ${APFLIGHT_PARAM_DOC} ${APFLIGHT_PARAM_FILES}
  DEPENDS ${CMAKE_SOURCE_DIR}/tools/param_gen.py ${APFLIGHT_PARAM_FILES}
  COMMENT "Generating the parameter table and reference"
  VERBATIM)
add_custom_target(apflight_param_gen DEPENDS ${APFLIGHT_PARAM_OUTPUTS})
