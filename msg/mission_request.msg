# SPDX-License-Identifier: BSD-3-Clause
# A mission for the onboard planner (src/modules/planner): a scenario, a goto or a return.
# The scenario travels as its YAML text (the sitl/scenarios format), so that the vehicle and
# apflight-plan parse one format with one parser and new path types need no message change.
# QUEUE_LENGTH 2
# MAX_INSTANCES 2
# One instance per link (the DDS bridge, the MAVLink mission protocol); the SITL script uses 0.
uint64 timestamp            # [us]
float64[3] target_ned_m     # KIND_GOTO: the point to fly to and hold [m]
uint32 sequence             # echoed in mission_ack
uint16 text_length          # KIND_MISSION: bytes of scenario_yaml used
uint8 kind                  # KIND_* below
uint8 source                # vehicle_command SOURCE_*
char[3072] scenario_yaml    # KIND_MISSION: the scenario YAML text (text_length bytes)
uint8 KIND_MISSION = 0
uint8 KIND_GOTO = 1
uint8 KIND_RETURN = 2
