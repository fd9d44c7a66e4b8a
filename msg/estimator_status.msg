# SPDX-License-Identifier: BSD-3-Clause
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
float32 innovation_nis_lpf  # worst sensor's low-passed NIS per dof (~1 while the model holds)
float32[3] gyro_bias_radps  # estimated IMU biases and baro offset
float32[3] accel_bias_mps2
float32 baro_bias_m
uint32 gnss_accepted
uint32 gnss_rejected
uint32 baro_accepted
uint32 baro_rejected
uint32 mag_accepted
uint32 mag_rejected
uint32 imu_rejected         # non-finite IMU samples dropped
uint32 accel_clipped        # IMU samples with a clipped accelerometer axis
uint32 bias_adaptations     # times the bias covariance inflation switched on
uint32 gnss_resets
uint32 baro_resets
uint8 health                # HEALTH_* below
bool initialised
bool dead_reckoning
bool bias_adapting          # innovations too large for the bias model: bias covariance inflated
bool accel_clipping         # a clipped accelerometer sample within the last 0.5 s
uint8 HEALTH_OK = 0
uint8 HEALTH_DEGRADED = 1
uint8 HEALTH_INVALID = 2
