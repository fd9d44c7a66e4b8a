# SPDX-License-Identifier: BSD-3-Clause
# The commander's answer to a vehicle_command.
# QUEUE_LENGTH 8
uint64 timestamp            # [us]
uint32 sequence             # of the command answered
uint16 command
uint8 result                # RESULT_* below
uint8 reason                # commander refusal reason code
char[64] reason_text        # human-readable reason, NUL-terminated
uint8 RESULT_ACCEPTED = 0
uint8 RESULT_REFUSED = 1
