# SPDX-License-Identifier: BSD-3-Clause
# The planner module's answer to a mission_request (or to a CMD_GOTO / CMD_RETURN command).
# QUEUE_LENGTH 4
uint64 timestamp            # [us]
uint64 handover_us          # in flight: vehicle time the new plan takes over (0: on the ground) [us]
float64 plan_ms             # wall time of the optimisation [ms]
float64 duration_s          # of the published trajectory [s]
uint32 sequence             # of the request answered
uint32 trajectory_id        # of the published trajectory (0 when refused)
uint8 kind                  # mission_request KIND_*
uint8 result                # RESULT_* below
char[120] reason_text       # why it was refused ("accepted" otherwise), NUL-terminated
uint8 RESULT_ACCEPTED = 0
uint8 RESULT_REFUSED = 1
