# SPDX-License-Identifier: BSD-3-Clause
# Barometer sample.
uint64 timestamp            # [us]
uint64 timestamp_sample     # [us]
float32 pressure_pa         # static pressure [Pa]
float32 altitude_m          # barometric altitude above home, positive up [m]
float32 temperature_c       # [deg C]
