# SPDX-License-Identifier: BSD-3-Clause
# Short waypoint route: a 90 deg turn flown at 8 m/s, a climb, a 3 s hover at a point (backward
# transition, hover, forward transition) and the last leg to the end hover. Format:
# docs/missions.md.
name: waypoints
description: "Short waypoint route: 90 deg turn, climb, hold, landing point"
start_ned_m: [0.0, 0.0, -10.0]
speed_mps: 12.0
path:
  type: waypoints
  waypoints:
    - ned_m: [60.0, 0.0, -12.0]       # 90 deg right turn (north -> east) at 8 m/s
      speed_mps: 8.0
      corridor_half_width_m: 4.0
    - ned_m: [60.0, 50.0, -14.0]      # hover here for 3 s
      hold_s: 3.0
    - ned_m: [20.0, 50.0, -14.0]      # end: backward transition, hover
corridor:
  box_half_size_m: [2.0, 2.0, 0.5]
planner:
  a_max_mps2: 3.0
  a_min_mps2: 3.0
  omega_max_radps: [1.5, 2.5, 1.5]
