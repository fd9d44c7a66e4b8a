# SPDX-License-Identifier: BSD-3-Clause
# Pitot-static airspeed sensor along the thrust axis x_b (SIM_PITOT_EN in SITL).
uint64 timestamp                 # publication time [us]
uint64 timestamp_sample          # sample time [us]
float32 differential_pressure_pa # total minus static pressure [Pa]
float32 indicated_airspeed_mps   # sign(dp) sqrt(2 |dp| / rho), along x_b [m/s]
