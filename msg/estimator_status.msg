# EKF health: innovations, test ratios, fusion counters.
uint64 timestamp            # [us]
float32[3] gnss_pos_innov_m
float32[3] gnss_vel_innov_mps
float32 baro_innov_m
float32 mag_innov
float32 gnss_pos_test_ratio # normalised innovation squared / gate (> 1: rejected)
float32 gnss_vel_test_ratio
float32 baro_test_ratio
float32 mag_test_ratio
uint32 gnss_accepted
uint32 gnss_rejected
uint32 baro_accepted
uint32 baro_rejected
uint32 mag_accepted
uint32 mag_rejected
uint32 imu_rejected         # non-finite IMU samples dropped
bool initialised
bool dead_reckoning
