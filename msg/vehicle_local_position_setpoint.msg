# SPDX-License-Identifier: BSD-3-Clause
# PX4's vehicle_local_position_setpoint, filled by px4_topics from trajectory_reference: the
# position, velocity and acceleration the MPC tracks (the trajectory in a mission, the hold
# point otherwise). Same names, types and units as PX4: NED; NaN where the stack has no such
# setpoint (it commands body rates, not a thrust vector or a yaw rate).
uint64 timestamp            # time since system start [us]
float32 x                   # North position [m]
float32 y                   # East position [m]
float32 z                   # Down position [m]
float32 vx                  # North velocity [m/s]
float32 vy                  # East velocity [m/s]
float32 vz                  # Down velocity [m/s]
float32[3] acceleration     # NED [m/s^2]
float32[3] thrust           # normalized thrust vector in NED [@nan] NaN: not a setpoint here
float32 yaw                 # heading of the multicopter FRD frame the reference implies, -pi..pi [rad] [@nan] NaN: no lateral axis
float32 yawspeed            # [rad/s] [@nan] NaN: not a setpoint here
