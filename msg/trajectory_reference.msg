# SPDX-License-Identifier: BSD-3-Clause
# The reference the MPC tracks at this instant (for logging and metrics).
uint64 timestamp            # [us]
float64 time_s              # time along the trajectory [s]
float64[3] position_m       # NED [m]
float64[3] velocity_mps     # NED [m/s]
float64[3] acceleration_mps2
float64[3] lateral_axis     # reference y_b (unit, NED)
float64 alpha_rad           # planner-model angle of attack
uint8 phase                 # PHASE_* below
uint8 PHASE_HOVER = 0
uint8 PHASE_FORWARD_TRANSITION = 1
uint8 PHASE_LEVEL = 2
uint8 PHASE_BACKWARD_TRANSITION = 3
