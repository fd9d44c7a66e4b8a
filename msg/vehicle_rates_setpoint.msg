# SPDX-License-Identifier: BSD-3-Clause
# PX4's vehicle_rates_setpoint, filled by px4_topics from rate_setpoint (what the 400 Hz loop
# tracks), about the multicopter FRD axes, as PX4 logs a tail-sitter.
uint64 timestamp            # time since system start [us]
float32 roll                # roll rate setpoint [rad/s]
float32 pitch               # pitch rate setpoint [rad/s]
float32 yaw                 # yaw rate setpoint [rad/s]
float32[3] thrust_body      # normalized thrust in multicopter FRD [-1, 1]: along -z
bool reset_integral
