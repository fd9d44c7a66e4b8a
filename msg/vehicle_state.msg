# SPDX-License-Identifier: BSD-3-Clause
# The state estimate used by the controllers (estimator output at the IMU rate).
uint64 timestamp            # [us]
uint64 timestamp_sample     # time of the IMU sample the estimate refers to [us]
float64[3] position_m       # NED position [m]
float64[3] velocity_mps     # NED velocity [m/s]
float64[4] q                # attitude, body->world unit quaternion (w, x, y, z)
float64[3] angular_velocity_radps  # bias-corrected body rate in B [rad/s]
float64[3] specific_force_mps2     # bias-corrected, low-passed specific force in B [m/s^2]
float32[3] position_std_m   # 1-sigma [m]
float32[3] velocity_std_mps # 1-sigma [m/s]
float32[3] attitude_std_rad # 1-sigma of the attitude error (roll, pitch, yaw-like in world) [rad]
bool attitude_valid
bool velocity_valid
bool position_valid
bool dead_reckoning         # no aiding from GNSS for more than the dead-reckoning threshold
