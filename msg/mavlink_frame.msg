# SPDX-License-Identifier: BSD-3-Clause
# One whole MAVLink 2 frame between the MAVLink module and a link another module owns (the HITL
# link: its driver thread reads and writes the device, the MAVLink module speaks the protocol).
# QUEUE_LENGTH 32
# MAX_INSTANCES 2
# Instance INSTANCE_FROM_LINK: frames the link received (not its own HIL messages); instance
# INSTANCE_TO_LINK: frames the MAVLink module sends on it. A telemetry burst is about a dozen
# frames and the link's thread drains the queue every millisecond.
uint64 timestamp            # [us]
uint8[280] bytes            # the frame as on the wire (mavlink::kMaxFrameBytes)
uint16 size                 # bytes used
uint8 INSTANCE_FROM_LINK = 0
uint8 INSTANCE_TO_LINK = 1
