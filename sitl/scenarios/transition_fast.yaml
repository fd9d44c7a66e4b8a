# SPDX-License-Identifier: BSD-3-Clause
# Aggressive transitions (the paper's fastest case: forward ~2 s, backward ~1.8 s): a short
# straight line flown level at 12 m/s between a hard forward and a hard backward transition.
name: transition_fast
description: "Fast forward transition -> level at 12 m/s -> fast backward transition"
start_ned_m: [0.0, 0.0, -10.0]
speed_mps: 12.0
path:
  type: line
  length_m: 90.0
  heading_deg: 0.0
corridor:
  box_half_size_m: [2.0, 2.0, 0.5]
planner:
  a_max_mps2: 6.0
  a_min_mps2: 6.5
  omega_max_radps: [1.5, 2.5, 1.5]
  piece_duration_s: 0.8
  time_weight: 3000.0             # strong time pressure: the transitions ride the a_t bounds
  weight_tangential_acc: 30000.0  # penalties scaled with it (at 2000 the bound was exceeded by 13 %)
  weight_speed: 30000.0
