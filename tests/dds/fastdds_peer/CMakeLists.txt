# SPDX-License-Identifier: BSD-3-Clause
# The Fast DDS peer of the interoperability test: fastddsgen types from the same generated IDL.
set(_fdg_dir ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen)
set(_fdg_out ${_fdg_dir}/vehicle_state.cxx ${_fdg_dir}/vehicle_statePubSubTypes.cxx)
add_custom_command(
  OUTPUT ${_fdg_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_fdg_dir}
  COMMAND ${APFLIGHT_FASTDDSGEN} -replace -d ${_fdg_dir} ${APFLIGHT_GENERATED_DIR}/idl/vehicle_state.idl
  DEPENDS ${APFLIGHT_GENERATED_DIR}/idl/vehicle_state.idl
  COMMENT "fastddsgen vehicle_state.idl"
  VERBATIM)
# fastddsgen's output and Fast DDS's headers are not held to our warning flags.
add_executable(fastdds_vehicle_state_sub fastdds_vehicle_state_sub.cpp ${_fdg_out})
add_dependencies(fastdds_vehicle_state_sub apflight_msg_gen)
target_include_directories(fastdds_vehicle_state_sub PRIVATE ${_fdg_dir})
target_link_libraries(fastdds_vehicle_state_sub PRIVATE fastrtps fastcdr)
set_target_properties(fastdds_vehicle_state_sub PROPERTIES OUTPUT_NAME fastdds-vehicle-state-sub
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
