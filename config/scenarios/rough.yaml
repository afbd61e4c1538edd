# Rough undulating ground on a gentle hill: value noise within +-0.3 m at
# wavelengths 8, 4 and 2 m (amplitude with the wavelength), a new ground for
# every trial seed, over a 3 m hill at 15 deg; unseen rocks past the crest.
# World frame: x up the hill, origin at the start. Units are in the key names.
name: rough
robot_config: config/sim.yaml
platform: warthog
drive: {reflected_inertia_kgm2: 5.0}  # as hill30
terrain:
  kind: rough
  rough_amplitude_m: 0.3
  rough_wavelength_min_m: 2.0
  rough_wavelength_max_m: 8.0
  rough_octaves: 3
  runup_m: 15.0
  slope_deg: 15.0
  hill_height_m: 3.0
  plateau_m: 25.0
  beyond_m: 5.0
  width_m: 40.0
  resolution_m: 0.25
  edge_round_m: 1.5
  friction: 1.0
rocks:
  count: 6
  shape: sphere
  size_min_m: 0.5
  size_max_m: 0.7
  from_crest_m: 3.0
  to_crest_m: 18.0
  half_width_m: 5.0
  min_gap_m: 2.0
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
