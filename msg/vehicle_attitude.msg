# SPDX-License-Identifier: BSD-3-Clause
# PX4's vehicle_attitude, filled by px4_topics from vehicle_state. As PX4 logs a tail-sitter:
# the FRD frame is the multicopter one of the hover (x belly, y right wing, z tail), so a hover
# reads level; Flight Review turns it to the fixed-wing frame in level flight.
uint64 timestamp            # time since system start [us]
uint64 timestamp_sample     # time of the raw data [us]
float32[4] q                # Hamilton quaternion (w, x, y, z), multicopter FRD to NED
float32[4] delta_q_reset    # change of q at the latest reset (the estimator does not reset q)
uint8 quat_reset_counter
