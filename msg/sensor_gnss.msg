# SPDX-License-Identifier: BSD-3-Clause
# GNSS fix, expressed in the local NED frame about the home origin (the driver converts).
# QUEUE_LENGTH 2
uint64 timestamp            # time of publication [us]
uint64 timestamp_sample     # time of validity of the fix [us] (publication minus latency)
float64[3] position_m       # NED position relative to home [m]
float32[3] velocity_mps     # NED velocity [m/s]
float32 position_std_m      # 1-sigma horizontal/vertical position accuracy [m]
float32 velocity_std_mps    # 1-sigma velocity accuracy [m/s]
uint8 fix_type              # 0 none, 3 3-D fix, 6 RTK fixed
uint8 satellites_used
uint8 FIX_NONE = 0
uint8 FIX_3D = 3
uint8 FIX_RTK = 6
