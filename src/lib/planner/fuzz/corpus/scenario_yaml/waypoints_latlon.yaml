name: ll
start_ned_m: [0, 0, -10]
path:
  type: waypoints
  home: {lat_deg: 47.0, lon_deg: 8.0, alt_m: 400}
  waypoints:
    - {lat_deg: 47.001, lon_deg: 8.0, alt_m: 420, hold_s: 4, speed_mps: 6, corridor_half_width_m: 3}
    - {lat_deg: 47.0, lon_deg: 8.001, alt_m: 410}
geofence: {max_distance_m: 500, min_height_m: 5, max_height_m: 60}
planner: {max_flight_path_angle_deg: 12, max_bank_deg: 30, time_budget_ms: 500}
