# SPDX-License-Identifier: BSD-3-Clause
module_name: mavlink
parameters:
  MAV_EN:
    type: int32
    default: 1
    min: 0
    max: 1
    description: Run the MAVLink link (0 off).
  MAV_SYS_ID:
    type: int32
    default: 1
    min: 1
    max: 250
    description: MAVLink system id of the vehicle.
  MAV_COMP_ID:
    type: int32
    default: 1
    min: 1
    max: 255
    description: MAVLink component id of the autopilot (1 MAV_COMP_ID_AUTOPILOT1).
  MAV_UDP_PORT:
    type: int32
    default: 18570
    min: 1
    max: 65535
    description: Local UDP port the vehicle receives MAVLink on.
  MAV_SER_BAUD:
    type: int32
    default: 57600
    min: 9600
    max: 921600
    description: Baud rate of the serial link (--mavlink-serial DEVICE), 8N1; one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600. The telemetry's bytes per second are checked against it at start-up.
  MAV_GCS_IP0:
    type: int32
    default: 127
    min: 0
    max: 255
    description: First byte of the IPv4 address the vehicle sends to before a ground station talks to it.
  MAV_GCS_IP1:
    type: int32
    default: 0
    min: 0
    max: 255
    description: Second byte of the default ground station address.
  MAV_GCS_IP2:
    type: int32
    default: 0
    min: 0
    max: 255
    description: Third byte of the default ground station address.
  MAV_GCS_IP3:
    type: int32
    default: 1
    min: 0
    max: 255
    description: Fourth byte of the default ground station address.
  MAV_GCS_PORT:
    type: int32
    default: 14550
    min: 1
    max: 65535
    description: UDP port of the default ground station (QGroundControl listens on 14550).
  MAV_RATE_ATT:
    type: float
    default: 20.0
    min: 0.0
    max: 100.0
    unit: Hz
    description: Rate of ATTITUDE and ATTITUDE_QUATERNION (0 off).
    in_flight: true
  MAV_RATE_POS:
    type: float
    default: 10.0
    min: 0.0
    max: 100.0
    unit: Hz
    description: Rate of LOCAL_POSITION_NED and GLOBAL_POSITION_INT (0 off).
    in_flight: true
  MAV_RATE_GPS:
    type: float
    default: 5.0
    min: 0.0
    max: 50.0
    unit: Hz
    description: Rate of GPS_RAW_INT (0 off).
    in_flight: true
  MAV_RATE_HUD:
    type: float
    default: 10.0
    min: 0.0
    max: 50.0
    unit: Hz
    description: Rate of VFR_HUD (0 off).
    in_flight: true
  MAV_RATE_SYS:
    type: float
    default: 2.0
    min: 0.0
    max: 10.0
    unit: Hz
    description: Rate of SYS_STATUS and EXTENDED_SYS_STATE (0 off); HEARTBEAT is always 1 Hz.
    in_flight: true
  MAV_CMD_RATE:
    type: float
    default: 20.0
    min: 1.0
    max: 200.0
    unit: Hz
    description: Commands and ground station heartbeats put on the bus per second; the excess is refused (commands) or dropped (heartbeats) and counted.
  MAV_HOME_LAT:
    type: float
    default: 47.397742
    min: -90.0
    max: 90.0
    unit: deg
    description: Latitude of the local NED origin (GLOBAL_POSITION_INT, GPS_RAW_INT).
  MAV_HOME_LON:
    type: float
    default: 8.545594
    min: -180.0
    max: 180.0
    unit: deg
    description: Longitude of the local NED origin.
  MAV_HOME_ALT:
    type: float
    default: 488.0
    min: -500.0
    max: 9000.0
    unit: m
    description: Altitude above mean sea level of the local NED origin.
