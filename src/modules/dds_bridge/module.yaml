# SPDX-License-Identifier: BSD-3-Clause
module_name: dds_bridge
parameters:
  DDS_EN:
    type: int32
    default: 1
    min: 0
    max: 1
    description: Run the DDS offboard link (0 off).
  DDS_DOMAIN:
    type: int32
    default: 0
    min: 0
    max: 232
    description: DDS domain id of the offboard link.
  DDS_VEH_ID:
    type: int32
    default: 1
    min: 1
    max: 250
    description: Vehicle id; the DDS namespace is vehicle<id> (rt/vehicle<id>/fmu/...).
  DDS_TRJ_DIST:
    type: float
    default: 20.0
    min: 0.5
    max: 500.0
    unit: m
    description: An uploaded trajectory is refused if it starts farther than this from the vehicle.
  DDS_CMD_RATE:
    type: float
    default: 50.0
    min: 1.0
    max: 1000.0
    unit: Hz
    description: Inbound samples per second put on the bus, per topic; the excess is dropped and counted.
