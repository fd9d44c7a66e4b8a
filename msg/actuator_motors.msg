# SPDX-License-Identifier: BSD-3-Clause
# PX4's actuator_motors, filled by px4_topics from motor_thrust: each motor's thrust demand
# normalized by its full-throttle thrust (VEH_MOT_MAX_N), NaN for a disarmed motor and for the
# unused channels, as PX4 does.
uint64 timestamp            # time since system start [us]
uint64 timestamp_sample     # time of the data the demand is based on [us]
float32[12] control         # normalized thrust [0, 1] [@nan] NaN: stopped
uint16 reversible_flags     # bit per reversible motor (none)
uint8 NUM_CONTROLS = 12
