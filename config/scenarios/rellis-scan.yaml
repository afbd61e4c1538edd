# Real off-road ground: the ground points (RELLIS-3D dirt, grass, asphalt,
# concrete, puddle, mud) of the RELLIS-3D frame 000001 (an Ouster OS1-64 on a
# Warthog), rasterised to the heightfield: the median height of each cell,
# holes filled from their neighbours, smoothed over 0.5 m, the ground under
# the start at z = 0. The sensor stands at the start, its x forward along
# world x. The scan lives in ../shared (beside the repository, never copied
# in): without it `ramp-sim run` stops with "cannot open", the tests skip.
# World frame: x forward, origin at the start. Units are in the key names.
name: rellis-scan
robot_config: config/sim.yaml
platform: warthog
drive: {reflected_inertia_kgm2: 5.0}  # as hill30
terrain:
  kind: scan
  scan_file: ../shared/data/ground/rellis3d/000001.bin
  scan_label_file: ../shared/data/ground/rellis3d/000001.label
  scan_ground_classes: "1 3 10 23 31 33"
  scan_x_m: 0.0
  scan_max_range_m: 40.0
  scan_smooth_m: 0.5
  hill_height_m: 0.0  # the scan's own relief only
  runup_m: 15.0       # with no hill the extent is runup_m + plateau_m + beyond_m
  plateau_m: 20.0
  beyond_m: 5.0
  width_m: 40.0
  resolution_m: 0.25
  edge_round_m: 1.0
  friction: 1.0
rocks: {count: 0}
structures: {count: 0}
start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0.0}
goal: {x_m: 30.0, y_m: 0.0, radius_m: 2.0}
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
