# SPDX-License-Identifier: BSD-3-Clause
# The vehicle's answer to a parameter_request (src/modules/param_server): a parameter's value
# and definition, or why the request was refused.
# QUEUE_LENGTH 16
uint64 timestamp            # [us]
float64 value               # the value it has now (after an accepted set: the new one)
float64 min                 # allowed range
float64 max
uint32 sequence             # of the request answered
uint16 index                # of the parameter in the table
uint16 count                # parameters on the vehicle
uint8 result                # RESULT_* below
uint8 type                  # TYPE_* below
bool in_flight              # may change while airborne
char[17] name               # NUL-terminated
char[24] unit               # NUL-terminated, empty when unitless
char[112] reason_text       # why a request was refused, NUL-terminated (empty when accepted)
uint8 RESULT_ACCEPTED = 0
uint8 RESULT_UNKNOWN = 1        # no parameter of that name or index
uint8 RESULT_OUT_OF_RANGE = 2
uint8 RESULT_WRONG_TYPE = 3     # not an integer for an int32 or bool parameter
uint8 RESULT_NOT_FINITE = 4
uint8 RESULT_NOT_IN_FLIGHT = 5  # not declared in_flight in module.yaml, and the vehicle is airborne
uint8 TYPE_FLOAT = 0
uint8 TYPE_INT32 = 1
uint8 TYPE_BOOL = 2
