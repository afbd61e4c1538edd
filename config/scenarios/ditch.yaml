# A ditch across the route: 0.5 m deep, a 1.5 m flat bottom, 20 deg walls
# (1.4 m of wall each side), the rims and the bottom's corners rounded over
# 1 m, at x = 20 m on flat ground; unseen rocks past it. The Warthog's 0.6 m
# wheels and 1 m wheelbase go down and up it; its rim hides the far side.
# World frame: x along the route, origin at the start on the ground. Units
# are in the key names.
name: ditch
robot_config: config/sim.yaml
platform: warthog
drive: {reflected_inertia_kgm2: 5.0}  # as hill30
terrain:
  kind: ditch
  ditch_x_m: 20.0
  ditch_depth_m: 0.5
  ditch_width_m: 1.5
  ditch_wall_deg: 20.0
  hill_height_m: 0.0
  runup_m: 15.0
  plateau_m: 25.0
  beyond_m: 5.0
  width_m: 30.0
  resolution_m: 0.25
  edge_round_m: 1.0
  friction: 1.0
rocks:
  count: 5
  shape: sphere
  size_min_m: 0.4
  size_max_m: 0.6
  from_crest_m: 4.0   # from the ditch's centre line (feature_x_m)
  to_crest_m: 15.0
  half_width_m: 4.0
  min_gap_m: 2.5
  goal_clearance_m: 2.0
structures: {count: 0}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0.0}
goal: {x_m: 40.0, y_m: 0.0, radius_m: 2.0}
lidar: {model: vlp16, rate_hz: 10.0, max_range_m: 100.0, range_noise_m: 0.01, x_m: 0.3, y_m: 0.0, z_m: 0.85}
odometry: {rate_hz: 50.0, latency_s: 0.01, position_noise_m: 0.0, yaw_noise_deg: 0.0}
outcome:
  time_limit_s: 60.0
  tip_roll_deg: 40.0
  tip_pitch_deg: 45.0
  slide_lateral_mps: 0.6
  slide_time_s: 0.5
  slide_distance_m: 1.0
  stuck_window_s: 10.0
  stuck_progress_m: 0.5
