# SPDX-License-Identifier: BSD-3-Clause
# The active trajectory: up to 64 pieces of 7th-order 3-D polynomials (MINCO, minimum snap).
# Piece i covers local time s in [0, duration_s[i]]; p(s) = sum_k c[i][k] s^k with
# coefficients[(i * 8 + k) * 3 + axis], axis in NED.
# SHARED_WRITERS
# Written by the onboard planner, the DDS bridge (a ground station's upload) and the simulator's
# script: one instance, the newest is the active one, the writes serialised.
uint64 timestamp            # [us]
float64[64] duration_s
float64[1536] coefficients  # 64 pieces x 8 coefficients x 3 axes
float64[3] start_position_m # p(0), for the commander's start-distance check [m]
uint64 start_time_us        # vehicle time of p(0) when the trajectory takes over in flight [us]; 0: CMD_MISSION_START sets it
uint32 trajectory_id        # changes with every upload
uint32 continues_trajectory_id  # the active trajectory this one takes over from at start_time_us (0: none)
uint16 piece_count
