# SPDX-License-Identifier: BSD-3-Clause
# Published whenever parameters change; modules re-read theirs.
# MAX_INSTANCES 2
# One instance per module that changes parameters at run time (mavlink, param_server).
uint64 timestamp            # [us]
uint32 instance             # increments with every change
