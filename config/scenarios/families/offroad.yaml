# A family of off-road hill scenarios (app/sim/family.hpp): a scenario file in
# which a value may be a range {min: a, max: b} (uniform; integer keys take
# whole numbers) or a list of choices (one taken uniformly), plus `variants:`,
# groups of partial scenarios of which each trial takes one entry per group,
# merged over the rest in the order written. The trial seed alone decides
# every value:
#   ramp-sim sample-family config/scenarios/families/offroad.yaml --seed 7
#   ramp-sim experiment --family config/scenarios/families/offroad.yaml \
#       --pipelines p1,p2,p3,ramp60 --trials 50 --seed 1 --out out/offroad
# This top level is the Warthog's scale (hill30, config/scenarios/hill30.yaml);
# the husky variant scales the course to the Husky (husky-hill30.yaml).
# Every range here loads for every sample: the goal stays on the plateau,
# short of the structures beyond it, for every slope and hill height
# (crest x = runup + height / tan(slope): 19.3 to 43.4 m here).
name: offroad
feasibility_margin: 0.8  # a trial is feasible when tan(steepest slope) < 0.8 * friction
robot_config: config/sim.yaml
platform: warthog
drive: {reflected_inertia_kgm2: 5.0}
terrain:
  runup_m: 15.0
  hill_height_m: {min: 3.0, max: 5.0}
  plateau_m: 42.0
  beyond_m: 15.0
  width_m: 50.0
  resolution_m: 0.25
  edge_round_m: {min: 0.5, max: 2.0}
  friction: {min: 0.6, max: 1.0}
rocks:
  count: {min: 4, max: 14}
  shape: [sphere, cylinder, box]
  size_min_m: {min: 0.4, max: 0.6}
  size_max_m: {min: 0.7, max: 0.9}  # never below size_min_m
  height_m: 0.0                      # cylinder, box: twice the size
  from_crest_m: {min: 2.0, max: 5.0}
  to_crest_m: {min: 15.0, max: 22.0}
  half_width_m: 8.0
  min_gap_m: {min: 1.6, max: 2.4}
  goal_clearance_m: 2.0
structures: {count: 7, height_m: 12.0, side_m: 6.0, spacing_m: 6.0, past_plateau_m: 3.0}
start: {x_m: 0.0, y_m: {min: -6.0, max: 6.0}, yaw_deg: {min: -30.0, max: 30.0}}
goal: {x_m: 58.0, y_m: {min: -8.0, max: 8.0}, radius_m: 2.0}
lidar:
  model: [vlp16, vlp32c]
  rate_hz: 10.0
  max_range_m: 100.0
  range_noise_m: 0.01
  x_m: 0.3
  y_m: 0.0
  z_m: {min: 0.7, max: 1.1}
odometry:
  rate_hz: 50.0
  latency_s: {min: 0.01, max: 0.05}
  position_noise_m: {min: 0.0, max: 0.03}
  yaw_noise_deg: {min: 0.0, max: 0.5}
outcome:
  time_limit_s: 60.0
  tip_roll_deg: 40.0
  tip_pitch_deg: 45.0
  slide_lateral_mps: 0.6
  slide_time_s: 0.5
  slide_distance_m: 1.0
  stuck_window_s: 10.0
  stuck_progress_m: 0.5
variants:
  # The vehicle and its course's scale, chosen as one.
  platform:
    - label: warthog  # the simulated Warthog at 5 m/s, as hill30.yaml
      platform: warthog
      robot_config: config/sim.yaml
      drive: {reflected_inertia_kgm2: 5.0}
      lidar: {x_m: 0.3}
    - label: husky  # the Husky at 1 m/s on a course at its scale, as husky-hill30.yaml
      platform: husky
      robot_config: config/husky.yaml
      drive: {reflected_inertia_kgm2: 1.0}  # as husky-hill30.yaml
      terrain:  # crest x 7.1 to 22.0 m
        runup_m: 5.0
        hill_height_m: {min: 1.5, max: 3.0}
        plateau_m: 24.0
        beyond_m: 8.0
        width_m: 24.0
        resolution_m: 0.1
        edge_round_m: {min: 0.3, max: 0.8}
      rocks:
        count: {min: 3, max: 8}
        size_min_m: {min: 0.25, max: 0.3}
        size_max_m: {min: 0.35, max: 0.45}
        from_crest_m: {min: 1.5, max: 3.0}
        to_crest_m: {min: 8.0, max: 10.0}
        half_width_m: 3.0
        min_gap_m: {min: 0.8, max: 1.2}
        goal_clearance_m: 1.0
      structures: {count: 5, height_m: 5.0, side_m: 1.0, spacing_m: 4.0, past_plateau_m: 2.0}
      start: {y_m: {min: -2.0, max: 2.0}}
      goal: {x_m: 28.0, y_m: {min: -3.0, max: 3.0}, radius_m: 1.0}
      lidar: {x_m: 0.1}
      outcome: {time_limit_s: 120.0, slide_lateral_mps: 0.3, stuck_window_s: 15.0,
                stuck_progress_m: 0.3}
  # The ground's kind (terrain.kind) and its own keys, merged over the
  # platform's course (so each kind runs at both scales). Every kind but the
  # saddle adds its relief to the profile hill; hill_height_m 0 removes the
  # hill. Rocks are measured from the kind's feature x (the crest, or the
  # ditch's centre line). The scan kind reads a real RELLIS-3D frame from
  # ../shared/data in place (a clone without ../shared cannot build it).
  terrain:
    - label: hill
      terrain:
        kind: profile
        slope_deg: {min: 10.0, max: 35.0}
    - label: side_slope  # a traverse across a 15-20 deg side slope, no hill
      terrain:
        kind: side_slope
        cross_slope_deg: {min: 15.0, max: 20.0}
        hill_height_m: 0.0
      structures: {count: 0}
    - label: ditch  # a ditch or gully across the route, no hill
      terrain:
        kind: ditch
        ditch_x_m: {min: 10.0, max: 16.0}
        ditch_depth_m: {min: 0.3, max: 0.8}
        ditch_width_m: {min: 1.0, max: 2.0}
        ditch_wall_deg: {min: 15.0, max: 25.0}
        hill_height_m: 0.0
      structures: {count: 0}
    - label: saddle  # the pass between two hills
      terrain:
        kind: saddle
        slope_deg: {min: 15.0, max: 25.0}
        saddle_gap_m: {min: 5.0, max: 8.0}
        saddle_drop_m: {min: 0.5, max: 1.5}
      structures: {count: 0}
    - label: rough  # undulating ground (seeded noise at three wavelengths) on a hill
      terrain:
        kind: rough
        slope_deg: {min: 10.0, max: 25.0}
        rough_amplitude_m: {min: 0.1, max: 0.3}
        rough_wavelength_min_m: 2.0
        rough_wavelength_max_m: 8.0
        rough_octaves: 3
    - label: scan  # the ground of a real off-road scan (RELLIS-3D), rasterised
      terrain:
        kind: scan
        scan_file: ../shared/data/ground/rellis3d/000001.bin
        scan_label_file: ../shared/data/ground/rellis3d/000001.label
        scan_ground_classes: "1 3 10 23 31 33"
        scan_x_m: 0.0
        scan_max_range_m: 40.0
        scan_smooth_m: 0.5
        hill_height_m: 0.0
      structures: {count: 0}
