# SPDX-License-Identifier: BSD-3-Clause
# MAVLink: message structs generated from messages.yaml, framing, checksum, signing, parser and
# the protocol's pieces (telemetry, commands, parameters, UDP, serial). No topics, no threads.
set(_mav_table ${CMAKE_CURRENT_SOURCE_DIR}/messages.yaml)
set(_mav_out ${APFLIGHT_GENERATED_DIR}/apflight/mavlink/messages.hpp
  ${APFLIGHT_GENERATED_DIR}/apflight/mavlink/messages.cpp)
add_custom_command(
  OUTPUT ${_mav_out}
  COMMAND ${APFLIGHT_PYTHON} ${CMAKE_SOURCE_DIR}/tools/mavlink_gen.py --out ${APFLIGHT_GENERATED_DIR} ${_mav_table}
  DEPENDS ${CMAKE_SOURCE_DIR}/tools/mavlink_gen.py ${_mav_table}
  COMMENT "Generating the MAVLink message structs"
  VERBATIM)
add_custom_target(apflight_mavlink_gen DEPENDS ${_mav_out})
apflight_library(NAME mavlink SOURCES
  ${APFLIGHT_GENERATED_DIR}/apflight/mavlink/messages.cpp
  frame.cpp parser.cpp sha256.cpp signing.cpp telemetry.cpp commands.cpp param_protocol.cpp
  udp_socket.cpp serial_port.cpp wait_readable.cpp link_budget.cpp stream_schedule.cpp
  pending_commands.cpp mission_items.cpp mission_protocol.cpp mission_progress.cpp
  DEPENDS apflight::param apflight::commander apflight::geo apflight::planner Eigen3::Eigen)
add_dependencies(apflight_mavlink apflight_mavlink_gen)
apflight_test(NAME mavlink SOURCES test/frame_test.cpp test/telemetry_test.cpp
  test/commands_test.cpp test/param_protocol_test.cpp test/stream_schedule_test.cpp
  test/serial_port_test.cpp test/link_budget_test.cpp test/mission_items_test.cpp test/mission_protocol_test.cpp
  test/mission_progress_test.cpp test/mission_upload_test.cpp
  DEPENDS apflight::mavlink apflight::planner apflight_test_support)
apflight_fuzz(NAME mavlink_parser SOURCES fuzz/mavlink_parser_fuzz.cpp DEPENDS apflight::mavlink)
apflight_fuzz(NAME mission_protocol SOURCES fuzz/mission_protocol_fuzz.cpp DEPENDS apflight::mavlink)
