# SPDX-License-Identifier: BSD-3-Clause
module_name: px4_topics
parameters:
  PX4_HOME_LAT_DEG:
    type: float
    default: 47.397742
    min: -90.0
    max: 90.0
    unit: deg
    description: WGS84 latitude of the local NED origin, for vehicle_gps_position and vehicle_local_position's reference (PX4's SITL home by default).
  PX4_HOME_LON_DEG:
    type: float
    default: 8.545594
    min: -180.0
    max: 180.0
    unit: deg
    description: WGS84 longitude of the local NED origin.
  PX4_HOME_ALT_M:
    type: float
    default: 488.0
    min: -500.0
    max: 9000.0
    unit: m
    description: Altitude above mean sea level of the local NED origin.
