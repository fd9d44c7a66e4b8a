# SPDX-License-Identifier: BSD-3-Clause
# A ground station's parameter request over the offboard link (apflight-gcs param), answered by
# the param_server module with parameter_value messages carrying the same sequence.
# QUEUE_LENGTH 8
uint64 timestamp            # [us]
float64 value               # KIND_SET: the new value
uint32 sequence             # echoed in parameter_value
uint16 index                # KIND_GET with an empty name: the parameter at this index
uint8 kind                  # KIND_* below
char[17] name               # NUL-terminated parameter name; empty: by index
uint8 KIND_GET = 1
uint8 KIND_SET = 2
uint8 KIND_LIST = 3         # every parameter, one parameter_value each (index 0 .. count-1)
