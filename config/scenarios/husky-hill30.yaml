# The Husky hardware test (Sec. V-B): a 30 deg forest hill at 1 m/s, scaled
# to the Husky (a lower hill, smaller rocks). Units are in the key names.
name: husky-hill30
robot_config: config/husky.yaml
platform: husky
drive: {reflected_inertia_kgm2: 1.0}  # the Husky's motors and gearboxes reflected to each wheel: it turns at ~0.46 of kinematic, as config/husky.yaml says (bare wheels: 0.1; docs/sim.md "Turning and the wheels' inertia")
terrain:
  runup_m: 5.0
  slope_deg: 30.0
  hill_height_m: 3.0
  plateau_m: 15.0
  beyond_m: 8.0
  width_m: 24.0
  resolution_m: 0.1
  edge_round_m: 0.6
  friction: 1.0
rocks:
  count: 6
  shape: sphere
  size_min_m: 0.3
  size_max_m: 0.45
  from_crest_m: 2.0
  to_crest_m: 9.0
  half_width_m: 3.0
  min_gap_m: 1.0
  goal_clearance_m: 1.0
structures: {count: 5, height_m: 5.0, side_m: 1.0, spacing_m: 4.0, past_plateau_m: 2.0}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0.0}
goal: {x_m: 22.0, y_m: 0.0, radius_m: 1.0}
lidar: {model: vlp16, rate_hz: 10.0, max_range_m: 100.0, range_noise_m: 0.01, x_m: 0.1, y_m: 0.0, z_m: 0.6}
odometry: {rate_hz: 50.0, latency_s: 0.01}
outcome: {time_limit_s: 90.0, tip_roll_deg: 40.0, tip_pitch_deg: 45.0, slide_lateral_mps: 0.3,
          slide_time_s: 0.5, stuck_window_s: 15.0, stuck_progress_m: 0.3}
