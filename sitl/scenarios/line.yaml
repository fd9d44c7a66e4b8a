# SPDX-License-Identifier: BSD-3-Clause
# Straight line: hover, forward transition, level flight, backward transition, hover at the end.
name: line
description: "Hover -> forward transition -> straight level flight -> backward transition -> hover"
start_ned_m: [0.0, 0.0, -10.0]
speed_mps: 10.0
path:
  type: line
  length_m: 150.0
  heading_deg: 0.0
corridor:
  box_half_size_m: [2.0, 2.0, 0.5]
planner:
  a_max_mps2: 3.0
  a_min_mps2: 3.0
  omega_max_radps: [1.5, 2.5, 1.5]
