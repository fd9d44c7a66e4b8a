# SPDX-License-Identifier: BSD-3-Clause
# Waypoint mission: 10 points, 30 m of climb in two legs, a 90 deg turn at waypoint 4 and a
# 135 deg turn at waypoint 7, cruise 12 m/s. Hover at the start, forward transition, the route,
# backward transition, hover at the last point. The two sharp turns are flown slower, at the
# fastest speed whose turn radius fits the corridor (the planner refuses them at 12 m/s:
# a 90 deg turn at 12 m/s passes 8.7 m from its point). Format: docs/missions.md.
name: mission10
description: "10-waypoint mission: 30 m climb, 90 and 135 deg turns, 12 m/s"
start_ned_m: [0.0, 0.0, -10.0]
speed_mps: 12.0
path:
  type: waypoints
  waypoints:
    - ned_m: [70.0, 0.0, -10.0]
    - ned_m: [170.0, 0.0, -25.0]      # climb 15 m over 100 m (8.5 deg)
    - ned_m: [250.0, 25.0, -25.0]
    - ned_m: [320.0, 25.0, -25.0]     # 90 deg right turn (north -> east)
      speed_mps: 8.0
      corridor_half_width_m: 4.0
    - ned_m: [320.0, 110.0, -40.0]    # climb 15 m over 85 m (10 deg)
    - ned_m: [340.0, 190.0, -40.0]
    - ned_m: [340.0, 270.0, -40.0]    # 135 deg right turn (east -> south-west)
      speed_mps: 4.5
      corridor_half_width_m: 5.0
    - ned_m: [270.0, 200.0, -40.0]
    - ned_m: [180.0, 170.0, -40.0]
    - ned_m: [100.0, 170.0, -40.0]    # end: backward transition, hover
corridor:
  box_half_size_m: [2.0, 2.0, 0.5]    # default corridor: 2 m across, 0.5 m vertically
planner:
  a_max_mps2: 3.0
  a_min_mps2: 3.0
  omega_max_radps: [1.5, 2.5, 1.5]
