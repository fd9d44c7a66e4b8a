# SPDX-License-Identifier: BSD-3-Clause
# Online estimate of the normal-force coefficient c_z = a_p^B_z / V^2.
uint64 timestamp            # [us]
float64 c_z                 # [1/m]
float64 specific_force_z_mps2   # filtered a_p^B_z [m/s^2]
float64 airspeed_mps        # speed used (ground speed: wind-free assumption) [m/s]
bool valid
bool clamped
float64 alpha_rad                   # angle of attack (wind-free), filtered while the slope learns [rad]
bool alpha_valid                    # false below 1 m/s (alpha undefined; alpha_rad is then 0)
float64 cz_alpha_slope_per_m_rad    # local slope dc_z/dalpha of the learnt c_z(alpha) at alpha_rad [1/(m rad)]
bool cz_alpha_slope_valid           # enough learnt c_z(alpha) bins around alpha_rad
float64 c_z_now                     # c_z carried over the low-pass's lag along the learnt curve: c_z + C(alpha now) - C(alpha_rad); c_z where C is not learnt at both [1/m]
