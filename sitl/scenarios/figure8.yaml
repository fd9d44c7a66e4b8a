# SPDX-License-Identifier: BSD-3-Clause
# Figure eight of two tangent circles at constant altitude, rest to rest at the crossing point
# (bank reversal at the crossing).
name: figure8
description: "Hover -> forward transition -> level figure eight -> backward transition -> hover"
start_ned_m: [0.0, 0.0, -10.0]
speed_mps: 12.0
path:
  type: figure8
  radius_m: 25.0                 # radius of each of the two circles (--radius)
  laps: 1.0
  heading_deg: 0.0
  turn: right
corridor:
  box_half_size_m: [2.0, 2.0, 0.5]
planner:
  a_max_mps2: 3.0
  a_min_mps2: 3.0
  omega_max_radps: [1.5, 2.5, 1.5]
