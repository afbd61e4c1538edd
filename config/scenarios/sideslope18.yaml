# A traverse: 45 m along x across a slope that rises 18 deg along +y (no
# hill), unseen rocks on the route past x = 18 m. At friction 1.0 a body on
# 18 deg holds (tan 18 deg = 0.32); a skid-steer turn on it slips downhill,
# which the outcome's slide distance counts.
# World frame: x along the traverse, y uphill, origin at the start on the
# ground. Units are in the key names.
name: sideslope18
robot_config: config/sim.yaml
platform: warthog
drive: {reflected_inertia_kgm2: 5.0}  # as hill30
terrain:
  kind: side_slope
  cross_slope_deg: 18.0
  hill_height_m: 0.0  # no hill: the rocks' feature x is runup_m
  runup_m: 15.0
  plateau_m: 30.0
  beyond_m: 5.0
  width_m: 30.0
  resolution_m: 0.25
  edge_round_m: 1.0
  friction: 1.0
rocks:
  count: 6
  shape: sphere
  size_min_m: 0.4
  size_max_m: 0.6
  from_crest_m: 3.0   # from x = runup_m
  to_crest_m: 20.0
  half_width_m: 4.0
  min_gap_m: 2.5
  goal_clearance_m: 2.0
structures: {count: 0}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0.0}
goal: {x_m: 45.0, y_m: 0.0, radius_m: 2.0}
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
