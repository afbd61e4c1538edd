# The Warthog hardware test (Sec. V-B): a 25 deg hill at 3 m/s with traffic
# cones beyond the crest, partly hidden by the slope. Units are in the key names.
name: warthog-cones25
robot_config: config/warthog.yaml
platform: warthog
drive: {reflected_inertia_kgm2: 5.0}  # the Warthog's drivetrain, as hill30: with the rockers it turns at ~0.5 of kinematic, as config/warthog.yaml says (docs/sim.md "Turning and the wheels' inertia")
terrain:
  runup_m: 12.0
  slope_deg: 25.0
  hill_height_m: 5.0
  plateau_m: 30.0
  beyond_m: 12.0
  width_m: 40.0
  resolution_m: 0.25
  edge_round_m: 1.5
  friction: 0.9
rocks:                 # traffic cones: 0.7 m tall, 0.18 m radius
  count: 14
  shape: cylinder
  size_min_m: 0.18
  size_max_m: 0.18
  height_m: 0.7
  from_crest_m: 2.0
  to_crest_m: 20.0
  half_width_m: 5.0
  min_gap_m: 1.8
  goal_clearance_m: 2.0
structures: {count: 0}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0.0}
goal: {x_m: 45.0, y_m: 0.0, radius_m: 2.0}
lidar: {model: vlp32c, rate_hz: 10.0, max_range_m: 100.0, range_noise_m: 0.01, x_m: 0.3, y_m: 0.0, z_m: 0.85}
odometry: {rate_hz: 50.0, latency_s: 0.01}
outcome: {time_limit_s: 60.0}
