# SPDX-License-Identifier: BSD-3-Clause
# Magnetometer sample in body frame B.
uint64 timestamp            # [us]
uint64 timestamp_sample     # [us]
float32[3] field_gauss      # magnetic field in B [gauss]
