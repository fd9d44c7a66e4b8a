# SPDX-License-Identifier: BSD-3-Clause
# Level circle: hover at the start point, forward transition along the circle, one lap of level
# flight at speed_mps, backward transition, hover at the start point again.
name: circle
description: "Hover -> forward transition -> level circle -> backward transition -> hover"
start_ned_m: [0.0, 0.0, -10.0]   # hover start (NED; 10 m above the take-off point)
speed_mps: 12.0                  # cruise speed = V_max (apflight-plan --speed)
# wind_ned_mps: [0.0, 4.0, 0.0]  # optional wind forecast (velocity of the air, NED, m/s;
#                                  default 0): a_t and body-rate limits hold in the air frame,
#                                  V_max stays the ground speed. The SITL's simulated wind is
#                                  set separately (apflight-sitl --wind).
path:
  type: circle
  radius_m: 25.0                 # --radius
  laps: 1.0
  heading_deg: 0.0               # leave the start point flying north
  turn: right
corridor:
  box_half_size_m: [2.0, 2.0, 0.5]
planner:
  a_max_mps2: 3.0                # forward transition (tangential acceleration bound)
  a_min_mps2: 3.0                # backward transition (tangential deceleration bound)
  omega_max_radps: [1.5, 2.5, 1.5]   # body-rate bounds, the paper's MPC bounds
