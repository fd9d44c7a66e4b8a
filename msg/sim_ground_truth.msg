# SPDX-License-Identifier: BSD-3-Clause
# SITL only: the plant's true state, for metrics and the --estimator truth mode.
uint64 timestamp            # [us]
float64[3] position_m       # NED [m]
float64[3] velocity_mps     # NED [m/s]
float64[4] q                # body->world (w, x, y, z)
float64[3] angular_velocity_radps  # in B [rad/s]
float64[3] specific_force_mps2     # true specific force in B [m/s^2]
float64[3] wind_mps         # NED wind [m/s]
float32[4] motor_thrust_n   # actual motor thrusts [N]
float32 airspeed_mps
float32 alpha_rad           # angle of attack
float32 beta_rad            # sideslip
bool ground_contact
