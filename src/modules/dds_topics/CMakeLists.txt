# SPDX-License-Identifier: BSD-3-Clause
# DDS side of the offboard link, shared by the bridge module, apflight-gcs and the tests:
# idlc's C types for the messages, the topic table generated from msg/dds_topics.yaml, and the
# participant / QoS / naming helpers. Not a module (no work items); always built.
set(_dds_dir ${APFLIGHT_GENERATED_DIR}/dds_c)
set(_dds_sources "")
foreach(f ${APFLIGHT_MSG_FILES})
  get_filename_component(n ${f} NAME_WE)
  add_custom_command(
    OUTPUT ${_dds_dir}/${n}.c ${_dds_dir}/${n}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_dds_dir}
    COMMAND ${APFLIGHT_IDLC} -x final -W no-implicit-extensibility -l c -o ${_dds_dir} ${APFLIGHT_GENERATED_DIR}/idl/${n}.idl
    DEPENDS ${APFLIGHT_GENERATED_DIR}/idl/${n}.idl
    COMMENT "idlc ${n}.idl"
    VERBATIM)
  list(APPEND _dds_sources ${_dds_dir}/${n}.c)
endforeach()
set(_table ${APFLIGHT_GENERATED_DIR}/apflight/dds/dds_topic_table.cpp)
add_custom_command(
  OUTPUT ${_table} ${APFLIGHT_GENERATED_DIR}/apflight/dds/dds_topic_table.hpp
  COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/dds_topics_gen.py --out ${APFLIGHT_GENERATED_DIR}
          --spec ${CMAKE_SOURCE_DIR}/msg/dds_topics.yaml ${APFLIGHT_MSG_FILES}
  DEPENDS ${CMAKE_SOURCE_DIR}/tools/dds_topics_gen.py ${CMAKE_SOURCE_DIR}/tools/msg_gen.py
          ${CMAKE_SOURCE_DIR}/msg/dds_topics.yaml ${APFLIGHT_MSG_FILES}
  COMMENT "Generating the DDS bridge topic table"
  VERBATIM)

# idlc's C output is not ours to hold to our warning flags.
add_library(apflight_dds_c_types STATIC ${_dds_sources})
add_dependencies(apflight_dds_c_types apflight_msg_gen)
target_include_directories(apflight_dds_c_types SYSTEM PUBLIC ${_dds_dir})
target_link_libraries(apflight_dds_c_types PUBLIC CycloneDDS::ddsc)

apflight_library(NAME dds_topics SOURCES ${_table} dds_participant.cpp
  DEPENDS apflight::bus apflight_dds_c_types)
