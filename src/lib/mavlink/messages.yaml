# SPDX-License-Identifier: BSD-3-Clause
# The MAVLink messages apflight speaks: the subset of the MAVLink common/minimal definitions it
# sends and receives. Fields are listed in definition order (as in the MAVLink XML); the
# generator (tools/mavlink_gen.py) sorts them into wire order (by type size, stable), computes
# each message's CRC_EXTRA from the name and the fields and fails the build if it differs from
# crc_extra below, which is the value the MAVLink definitions publish. Extension fields follow
# the base fields on the wire in definition order and do not enter CRC_EXTRA.
# A field is [name, type] or [name, type, array_length]; types: uint8_t int8_t uint16_t int16_t
# uint32_t int32_t uint64_t int64_t float double char.
HEARTBEAT:
  id: 0
  crc_extra: 50
  fields:
    - [type, uint8_t]
    - [autopilot, uint8_t]
    - [base_mode, uint8_t]
    - [custom_mode, uint32_t]
    - [system_status, uint8_t]
    - [mavlink_version, uint8_t]
SYS_STATUS:
  id: 1
  crc_extra: 124
  fields:
    - [onboard_control_sensors_present, uint32_t]
    - [onboard_control_sensors_enabled, uint32_t]
    - [onboard_control_sensors_health, uint32_t]
    - [load, uint16_t]
    - [voltage_battery, uint16_t]
    - [current_battery, int16_t]
    - [battery_remaining, int8_t]
    - [drop_rate_comm, uint16_t]
    - [errors_comm, uint16_t]
    - [errors_count1, uint16_t]
    - [errors_count2, uint16_t]
    - [errors_count3, uint16_t]
    - [errors_count4, uint16_t]
PARAM_REQUEST_READ:
  id: 20
  crc_extra: 214
  fields:
    - [target_system, uint8_t]
    - [target_component, uint8_t]
    - [param_id, char, 16]
    - [param_index, int16_t]
PARAM_REQUEST_LIST:
  id: 21
  crc_extra: 159
  fields:
    - [target_system, uint8_t]
    - [target_component, uint8_t]
PARAM_VALUE:
  id: 22
  crc_extra: 220
  fields:
    - [param_id, char, 16]
    - [param_value, float]
    - [param_type, uint8_t]
    - [param_count, uint16_t]
    - [param_index, uint16_t]
PARAM_SET:
  id: 23
  crc_extra: 168
  fields:
    - [target_system, uint8_t]
    - [target_component, uint8_t]
    - [param_id, char, 16]
    - [param_value, float]
    - [param_type, uint8_t]
GPS_RAW_INT:
  id: 24
  crc_extra: 24
  fields:
    - [time_usec, uint64_t]
    - [fix_type, uint8_t]
    - [lat, int32_t]
    - [lon, int32_t]
    - [alt, int32_t]
    - [eph, uint16_t]
    - [epv, uint16_t]
    - [vel, uint16_t]
    - [cog, uint16_t]
    - [satellites_visible, uint8_t]
  extensions:
    - [alt_ellipsoid, int32_t]
    - [h_acc, uint32_t]
    - [v_acc, uint32_t]
    - [vel_acc, uint32_t]
    - [hdg_acc, uint32_t]
    - [yaw, uint16_t]
ATTITUDE:
  id: 30
  crc_extra: 39
  fields:
    - [time_boot_ms, uint32_t]
    - [roll, float]
    - [pitch, float]
    - [yaw, float]
    - [rollspeed, float]
    - [pitchspeed, float]
    - [yawspeed, float]
ATTITUDE_QUATERNION:
  id: 31
  crc_extra: 246
  fields:
    - [time_boot_ms, uint32_t]
    - [q1, float]
    - [q2, float]
    - [q3, float]
    - [q4, float]
    - [rollspeed, float]
    - [pitchspeed, float]
    - [yawspeed, float]
  extensions:
    - [repr_offset_q, float, 4]
LOCAL_POSITION_NED:
  id: 32
  crc_extra: 185
  fields:
    - [time_boot_ms, uint32_t]
    - [x, float]
    - [y, float]
    - [z, float]
    - [vx, float]
    - [vy, float]
    - [vz, float]
GLOBAL_POSITION_INT:
  id: 33
  crc_extra: 104
  fields:
    - [time_boot_ms, uint32_t]
    - [lat, int32_t]
    - [lon, int32_t]
    - [alt, int32_t]
    - [relative_alt, int32_t]
    - [vx, int16_t]
    - [vy, int16_t]
    - [vz, int16_t]
    - [hdg, uint16_t]
VFR_HUD:
  id: 74
  crc_extra: 20
  fields:
    - [airspeed, float]
    - [groundspeed, float]
    - [heading, int16_t]
    - [throttle, uint16_t]
    - [alt, float]
    - [climb, float]
COMMAND_INT:
  id: 75
  crc_extra: 158
  fields:
    - [target_system, uint8_t]
    - [target_component, uint8_t]
    - [frame, uint8_t]
    - [command, uint16_t]
    - [current, uint8_t]
    - [autocontinue, uint8_t]
    - [param1, float]
    - [param2, float]
    - [param3, float]
    - [param4, float]
    - [x, int32_t]
    - [y, int32_t]
    - [z, float]
COMMAND_LONG:
  id: 76
  crc_extra: 152
  fields:
    - [target_system, uint8_t]
    - [target_component, uint8_t]
    - [command, uint16_t]
    - [confirmation, uint8_t]
    - [param1, float]
    - [param2, float]
    - [param3, float]
    - [param4, float]
    - [param5, float]
    - [param6, float]
    - [param7, float]
COMMAND_ACK:
  id: 77
  crc_extra: 143
  fields:
    - [command, uint16_t]
    - [result, uint8_t]
  extensions:
    - [progress, uint8_t]
    - [result_param2, int32_t]
    - [target_system, uint8_t]
    - [target_component, uint8_t]
EXTENDED_SYS_STATE:
  id: 245
  crc_extra: 130
  fields:
    - [vtol_state, uint8_t]
    - [landed_state, uint8_t]
STATUSTEXT:
  id: 253
  crc_extra: 83
  fields:
    - [severity, uint8_t]
    - [text, char, 50]
  extensions:
    - [id, uint16_t]
    - [chunk_seq, uint8_t]
BATTERY_STATUS:
  id: 147
  crc_extra: 154
  fields:
    - [id, uint8_t]
    - [battery_function, uint8_t]
    - [type, uint8_t]
    - [temperature, int16_t]
    - [voltages, uint16_t, 10]
    - [current_battery, int16_t]
    - [current_consumed, int32_t]
    - [energy_consumed, int32_t]
    - [battery_remaining, int8_t]
MISSION_CURRENT:
  id: 42
  crc_extra: 28
  fields:
    - [seq, uint16_t]
  extensions:
    - [total, uint16_t]
    - [mission_state, uint8_t]
    - [mission_mode, uint8_t]
MISSION_REQUEST_LIST:
  id: 43
  crc_extra: 132
  fields:
    - [target_system, uint8_t]
    - [target_component, uint8_t]
  extensions:
    - [mission_type, uint8_t]
MISSION_COUNT:
  id: 44
  crc_extra: 221
  fields:
    - [target_system, uint8_t]
    - [target_component, uint8_t]
    - [count, uint16_t]
  extensions:
    - [mission_type, uint8_t]
MISSION_CLEAR_ALL:
  id: 45
  crc_extra: 232
  fields:
    - [target_system, uint8_t]
    - [target_component, uint8_t]
  extensions:
    - [mission_type, uint8_t]
MISSION_ITEM_REACHED:
  id: 46
  crc_extra: 11
  fields:
    - [seq, uint16_t]
MISSION_ACK:
  id: 47
  crc_extra: 153
  fields:
    - [target_system, uint8_t]
    - [target_component, uint8_t]
    - [type, uint8_t]
  extensions:
    - [mission_type, uint8_t]
MISSION_REQUEST_INT:
  id: 51
  crc_extra: 196
  fields:
    - [target_system, uint8_t]
    - [target_component, uint8_t]
    - [seq, uint16_t]
  extensions:
    - [mission_type, uint8_t]
MISSION_ITEM_INT:
  id: 73
  crc_extra: 38
  fields:
    - [target_system, uint8_t]
    - [target_component, uint8_t]
    - [seq, uint16_t]
    - [frame, uint8_t]
    - [command, uint16_t]
    - [current, uint8_t]
    - [autocontinue, uint8_t]
    - [param1, float]
    - [param2, float]
    - [param3, float]
    - [param4, float]
    - [x, int32_t]
    - [y, int32_t]
    - [z, float]
  extensions:
    - [mission_type, uint8_t]
HIL_ACTUATOR_CONTROLS:
  id: 93
  crc_extra: 47
  fields:
    - [time_usec, uint64_t]
    - [controls, float, 16]
    - [mode, uint8_t]
    - [flags, uint64_t]
HIL_SENSOR:
  id: 107
  crc_extra: 108
  fields:
    - [time_usec, uint64_t]
    - [xacc, float]
    - [yacc, float]
    - [zacc, float]
    - [xgyro, float]
    - [ygyro, float]
    - [zgyro, float]
    - [xmag, float]
    - [ymag, float]
    - [zmag, float]
    - [abs_pressure, float]
    - [diff_pressure, float]
    - [pressure_alt, float]
    - [temperature, float]
    - [fields_updated, uint32_t]
  extensions:
    - [id, uint8_t]
HIL_GPS:
  id: 113
  crc_extra: 124
  fields:
    - [time_usec, uint64_t]
    - [fix_type, uint8_t]
    - [lat, int32_t]
    - [lon, int32_t]
    - [alt, int32_t]
    - [eph, uint16_t]
    - [epv, uint16_t]
    - [vel, uint16_t]
    - [vn, int16_t]
    - [ve, int16_t]
    - [vd, int16_t]
    - [cog, uint16_t]
    - [satellites_visible, uint8_t]
  extensions:
    - [id, uint8_t]
    - [yaw, uint16_t]
