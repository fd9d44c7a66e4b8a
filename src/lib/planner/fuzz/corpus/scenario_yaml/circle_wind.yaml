# Seed with the optional wind forecast (air-frame planner limits).
name: circle_wind
start_ned_m: [0.0, 0.0, -10.0]
speed_mps: 12.0
wind_ned_mps: [0.0, 4.0, 0.0]
path:
  type: circle
  radius_m: 25.0
  heading_deg: 0.0
  turn: right
corridor:
  box_half_size_m: [2.0, 2.0, 0.5]
