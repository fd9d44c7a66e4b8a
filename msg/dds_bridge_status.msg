# SPDX-License-Identifier: BSD-3-Clause
# Health of the DDS offboard link (src/modules/dds_bridge): traffic counts and inbound samples
# rejected by validation, with the reason of the latest one. Published at 2 Hz and on a rejection.
uint64 timestamp            # [us]
uint64 last_rejected_us     # when the latest rejection happened [us] (0: none yet)
uint32 samples_out          # samples written to DDS
uint32 samples_in           # inbound samples taken from DDS
uint32 accepted_in          # inbound samples that passed validation and went on the bus
uint32 rejected_in          # inbound samples dropped by validation
uint32 dropped_in           # inbound samples over the DDS_CMD_RATE budget, dropped unread
uint32[13] rejected_by_reason  # per offboard_validation::Reason code
uint32 write_failures       # DDS writes that returned an error
uint32 tap_overflows        # rate-limited samples dropped because the bridge thread fell behind
uint32 bus_overruns         # every-message topics: bus messages overwritten before the bridge read them
uint32 last_rejected_sequence  # sequence of the latest rejected command or parameter request
char[64] last_reason_text   # latest rejection, human-readable, NUL-terminated
uint8 last_reason           # offboard_validation::Reason of the latest rejection
uint8 last_rejected_topic   # TOPIC_* of the latest rejection
uint8 TOPIC_VEHICLE_COMMAND = 1
uint8 TOPIC_TRAJECTORY = 2
uint8 TOPIC_PARAMETER_REQUEST = 3
uint8 TOPIC_MISSION_REQUEST = 4
