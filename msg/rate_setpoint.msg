# SPDX-License-Identifier: BSD-3-Clause
# What the 400 Hz loop is tracking and what it demanded (for logging and tuning).
uint64 timestamp            # [us]
float32[3] angular_velocity_radps   # rate setpoint [rad/s]
float32[3] moment_nm        # moment demand [N m]
float32[3] external_moment_nm  # external-moment observer estimate, subtracted from the demand [N m]
float32 thrust_n            # collective thrust demand [N]
float32 thrust_acc_mps2     # thrust-axis acceleration setpoint [m/s^2]
uint8 source                # SOURCE_* below
uint8 SOURCE_MPC = 0
uint8 SOURCE_HOVER_FALLBACK = 1
uint8 SOURCE_TAKEOFF_LAND = 2
uint8 SOURCE_IDLE = 3
