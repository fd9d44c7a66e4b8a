# SPDX-License-Identifier: BSD-3-Clause
# One IMU sample: bias-uncorrected gyro and accelerometer in body frame B.
# QUEUE_LENGTH 4
# MAX_INSTANCES 2
uint64 timestamp            # time of publication [us]
uint64 timestamp_sample     # time the sample was taken [us]
uint32 device_id            # driver/instance identifier
uint32 error_count          # driver error counter (saturation, bad reads)
float32[3] gyro_radps       # angular rate in B [rad/s]
float32[3] accel_mps2       # specific force in B [m/s^2] (reads +g along the up axis at rest)
uint32 dt_us                # integration interval of this sample [us]
uint8 clip_mask             # bit i: axis i saturated (accel bits 0-2, gyro bits 3-5)
