# SPDX-License-Identifier: BSD-3-Clause
# PX4's vehicle_angular_velocity, filled by px4_topics from vehicle_state.
uint64 timestamp            # time since system start [us]
uint64 timestamp_sample     # time of the IMU sample [us]
float32[3] xyz              # bias-corrected angular velocity about the multicopter FRD axes [rad/s]
