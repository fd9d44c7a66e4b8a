# SPDX-License-Identifier: BSD-3-Clause
# PX4's vehicle_gps_position (sensor_gps format), filled by px4_topics from sensor_gnss: the
# local NED fix projected to WGS84 about the home position (PX4_HOME_* parameters).
uint64 timestamp            # time since system start [us]
uint64 timestamp_sample     # time of validity of the fix [us]
float64 latitude_deg        # [deg]
float64 longitude_deg       # [deg]
float64 altitude_msl_m      # altitude above MSL [m]
float32 s_variance_m_s      # speed accuracy [m/s]
float32 eph                 # horizontal position accuracy [m]
float32 epv                 # vertical position accuracy [m]
float32 vel_m_s             # ground speed [m/s]
float32 vel_n_m_s           # North velocity [m/s]
float32 vel_e_m_s           # East velocity [m/s]
float32 vel_d_m_s           # Down velocity [m/s]
float32 cog_rad             # course over ground, -pi..pi [rad]
uint32 device_id
uint8 fix_type              # PX4 FIX_TYPE_*: 0/1 none, 3 3-D, 6 RTK fixed
uint8 satellites_used
bool vel_ned_valid
