# SPDX-License-Identifier: BSD-3-Clause
# PX4's vehicle_attitude_setpoint, filled by px4_topics from mpc_command: the attitude the MPC
# predicts for its next stage (the stack tracks rates, so this is the attitude it steers to).
uint64 timestamp            # time since system start [us]
float32 yaw_sp_move_rate    # [rad/s] (no user yaw input: 0)
float32[4] q_d              # desired Hamilton quaternion (w, x, y, z), multicopter FRD to NED
float32[3] thrust_body      # normalized thrust in multicopter FRD [-1, 1]: along -z
bool reset_integral
bool fw_control_yaw_wheel
