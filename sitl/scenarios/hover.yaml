# SPDX-License-Identifier: BSD-3-Clause
# Hover at the start point (no transition): the take-off / station-keeping reference.
name: hover
description: "Hover at the start point at rest"
start_ned_m: [0.0, 0.0, -5.0]    # 5 m above the take-off point
speed_mps: 1.0                   # unused for hover (no motion), kept for a valid V_max
path:
  type: hover
  hover_s: 20.0
