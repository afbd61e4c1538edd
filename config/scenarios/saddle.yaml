# A pass between two hills: a 4 m ridge across the route, 25 deg flanks, its
# top 2 m lower over 6 m at the route, so the route climbs 2 m at ~13 deg
# over the saddle point while the hills either side rise to 4 m; down the
# far side at the same grade. Unseen rocks on the pass's top.
# World frame: x along the route, origin at the start on the ground. Units
# are in the key names.
name: saddle
robot_config: config/sim.yaml
platform: warthog
drive: {reflected_inertia_kgm2: 5.0}  # as hill30
terrain:
  kind: saddle
  saddle_gap_m: 6.0
  saddle_drop_m: 2.0
  runup_m: 15.0
  slope_deg: 25.0
  hill_height_m: 4.0
  plateau_m: 10.0   # the pass's top along x
  beyond_m: 15.0    # past the far foot
  width_m: 40.0
  resolution_m: 0.25
  edge_round_m: 1.5
  friction: 1.0
rocks:
  count: 3
  shape: sphere
  size_min_m: 0.4
  size_max_m: 0.5
  from_crest_m: 2.0   # from the crest of the pass (feature_x_m)
  to_crest_m: 9.0
  half_width_m: 3.0
  min_gap_m: 2.5
  goal_clearance_m: 2.0
structures: {count: 0}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0.0}
goal: {x_m: 50.0, y_m: 0.0, radius_m: 2.0}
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
