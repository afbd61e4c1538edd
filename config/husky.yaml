# Clearpath Husky on hardware: ~0.99 m x 0.67 m, top speed 1 m/s (the paper's
# forest hill runs). Units are in the key names.
# `ramp check-config config/warthog.yaml` validates it and prints every
# effective setting with its unit and meaning.
platform: husky

map:
  size_m: 100.0              # robot-centred square, rolls with the robot
  resolution_m: 0.2
  inflation_radius_m: 0.3    # known-free disc around each ground point
  memory_window_s: 2.0       # persistent memory: raw maps of the last t seconds
  raytrace_range_m: 40.0     # raytracing baseline (pipelines 1 and 2)
  normal_radius_m: 0.6       # neighbourhood of the surface-normal fit
  ground:
    max_ground_slope_deg: 20.0
    max_step_height_m: 0.15
    obstacle_min_height_m: 0.25
    obstacle_max_height_m: 2.0

planner:
  pipeline: ramp             # p1 | p2 | p3 | ramp (Table I of the paper)
  horizon_s: 10.0            # T
  rate_hz: 20.0              # f; rollout step 1/f = 0.05 s
  samples: 4096
  threads: 2
  noise_std_mps: 0.8
  temperature: 1.0
  alpha: 60.0
  beta: 0.99
  gamma: 50.0
  s_default_mps: 0.1
  goal_radius_m: 1.0
  seed: 1

vehicle:
  length_m: 0.99
  width_m: 0.67
  track_width_m: 0.555
  track_slip_factor: 1.5
  cog_height_m: 0.25
  max_wheel_speed_mps: 1.0
  max_wheel_accel_mps2: 2.0

risk:
  max_slope_deg: 45.0        # lambda1
  turn_slope_min_deg: 15.0   # xi_min
  max_heading_dev_deg: 30.0  # lambda2
  tip_safety_factor: 1.0     # lambda3

lidar:
  model: vlp16
  bind_address: 0.0.0.0
  data_port: 2368
  position_port: 8308
  allowed_sources: [192.168.131.20]
  calibration_file: ""
  metadata_file: ""
  cut_angle_deg: 0.0
  slice_deg: 90.0
  min_range_m: 0.5           # masks self-hits on the chassis
  max_range_m: 100.0
  receive_buffer_bytes: 20971520
  extrinsics:
    x_m: 0.1
    y_m: 0.0
    z_m: 0.6
    roll_deg: 0.0
    pitch_deg: 0.0
    yaw_deg: 0.0

can:
  transport: socketcan
  interface: can0
  socket_path: /tmp/ramp-can.sock
  protocol: cia402
  left_node_id: 1
  right_node_id: 2
  counts_per_mps: 1000.0
  command_timeout_s: 0.25

dds:
  enabled: true
  domain_id: 0
  config_uri: file://config/cyclonedds-loopback.xml
  topic_prefix: ramp

watchdog:
  pose_timeout_s: 0.2
  lidar_timeout_s: 0.5
  goal_timeout_s: 0.0
  can_timeout_s: 0.5
  stop_decel_mps2: 2.0

runtime:
  rt_mode: best-effort       # off | best-effort | strict
  planner_priority: 80
  mapper_priority: 70
  lidar_priority: 85
  can_priority: 90
  planner_cpu: -1
  mapper_cpu: -1
  io_cpu: -1
