# SPDX-License-Identifier: BSD-3-Clause
# PX4's vehicle_local_position (the fields Flight Review, pyulog and PlotJuggler read), filled
# by px4_topics from vehicle_state. Same names, types and units as PX4: NED about the home
# origin; heading of the multicopter FRD frame, as PX4 logs a tail-sitter.
uint64 timestamp            # time since system start [us]
uint64 timestamp_sample     # time of the raw data the estimate refers to [us]
uint64 ref_timestamp        # time the reference (home) position was set [us]
float64 ref_lat             # reference point latitude [deg]
float64 ref_lon             # reference point longitude [deg]
float32 x                   # North position [m]
float32 y                   # East position [m]
float32 z                   # Down position [m]
float32 vx                  # North velocity [m/s]
float32 vy                  # East velocity [m/s]
float32 vz                  # Down velocity [m/s]
float32 z_deriv             # Down position time derivative [m/s]
float32 ax                  # North acceleration [m/s^2]
float32 ay                  # East acceleration [m/s^2]
float32 az                  # Down acceleration [m/s^2]
float32 heading             # yaw of the multicopter FRD frame in NED, -pi..pi [rad]
float32 ref_alt             # reference altitude AMSL [m]
float32 eph                 # 1-sigma horizontal position error [m]
float32 epv                 # 1-sigma vertical position error [m]
float32 evh                 # 1-sigma horizontal velocity error [m/s]
float32 evv                 # 1-sigma vertical velocity error [m/s]
bool xy_valid
bool z_valid
bool v_xy_valid
bool v_z_valid
bool xy_global              # (x, y) has a valid global reference (ref_lat, ref_lon)
bool z_global               # z has a valid global reference (ref_alt)
bool dead_reckoning
