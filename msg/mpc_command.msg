# SPDX-License-Identifier: BSD-3-Clause
# The MPC's command to the 400 Hz loop: predicted next-stage body rate and thrust acceleration.
uint64 timestamp            # [us]
uint64 timestamp_sample     # time of the state estimate the solution started from [us]
float64[3] angular_velocity_radps  # body-rate setpoint in B [rad/s]
float64 thrust_acc_mps2     # thrust-axis acceleration setpoint a_T (along x_b) [m/s^2]
float64[4] motor_thrust_n   # predicted motor thrusts f_c at the next stage [N]
float64[4] q_predicted      # predicted attitude at the next stage, body->world (w, x, y, z)
bool valid
