# Online estimate of the normal-force coefficient c_z = a_p^B_z / V^2.
uint64 timestamp            # [us]
float64 c_z                 # [1/m]
float64 specific_force_z_mps2   # filtered a_p^B_z [m/s^2]
float64 airspeed_mps        # speed used (ground speed: wind-free assumption) [m/s]
bool valid
bool clamped
