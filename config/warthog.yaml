# Clearpath Warthog on hardware: ~1.52 m x 1.38 m, top speed 5 m/s, operated
# at up to 3 m/s (as in the paper's hardware runs). Units are in the key names.
# `ramp check-config config/warthog.yaml` validates it and prints every
# effective setting with its unit and meaning.
platform: warthog  # a robot: every key set here, within its ceilings (docs/running.md "Configuration")

map:
  size_m: 100.0              # robot-centred square, rolls with the robot
  resolution_m: 0.2
  inflation_radius_m: 0.4    # known-free disc around each ground point
  memory_window_s: 2.0       # persistent memory: raw maps of the last t seconds
  raytrace_range_m: 40.0     # raytracing baseline (pipelines 1 and 2)
  normal_radius_m: 0.6       # neighbourhood of the surface-normal fit
  ground:
    max_ground_slope_deg: 35.0
    max_step_height_m: 0.15
    obstacle_min_height_m: 0.25
    obstacle_max_height_m: 2.0
    cell_size_m: 0.5  # [m] cell of the classifier's ground-height grid
    flat_slope_deg: 15  # [deg] ground rising faster than this from visible ground needs slope neighbours above and below (an object top has none)
    island_slope_deg: 5  # [deg] a small ground patch with unseen space around it is ground only within a step of the ground seen around it plus this slope across the gap (a rock top seen over a crest is not)
  normal_min_cells: 6  # supported cells needed within normal_radius_m for a normal (else NaN)
  min_range_m: 1  # [m] returns closer to the sensor than this are dropped (self-hits)
  start_ground_radius_m: 2.0  # [m] known ground under the robot at a (re)start (VLP-32C lowest beam -25 deg, 0.85 m up: flat ground from 1.82 m)
  max_points: 262144  # most points one update takes (buffers are sized for it at start)
  deskew_step_s: 0.0005  # [s] time grid on which the pose is interpolated for deskewing
  threads: 1  # threads of the map update (1: serial, no TBB)
  shadow_range_m: 0  # [m] the sensor's shadow for planner.unknown_stop_m; 0: off (not measured on this robot; docs/mapping.md "The sensor's shadow")

planner:
  pipeline: ramp             # p1 | p2 | p3 | ramp (Table I of the paper)
  horizon_s: 10.0            # T
  rate_hz: 20.0              # f; rollout step 1/f = 0.05 s
  samples: 8192
  threads: 2
  noise_std_mps: 0.8
  temperature: 0.02         # relative to the cost spread (docs/planner.md)
  reading: known_ttr         # reading of equation (1), as config/sim.yaml on the same Warthog body; see docs/planner.md "Readings of equation (1)"
  alpha: 60.0                # the paper's alpha (25-75): weight of speed in unknown space
  beta: 0.99
  gamma: 50.0
  s_default_mps: 0.1
  goal_radius_m: 1.0
  seed: 1
  iterations: 1  # MPPI iterations per planning cycle
  noise_knot_s: 1  # [s] noise is drawn at knots this far apart and interpolated (0 = every step)
  smoothing_half_window: 4  # [steps] Savitzky-Golay half window n (window 2n+1) on the controls; 0 = off
  footprint_radius_m: 0.8  # [m] blocked cells are grown by this radius: the rollouts check the robot centre
  footprint_corner_x_m: 0.5  # [m] corner circles' centres at +-x: the Warthog's axles (the bench body's wheelbase 1.0 m)
  footprint_corner_y_m: 0.55  # [m] ... and +-y: its wheels (track 1.1 m)
  footprint_corner_radius_m: 0.4  # [m] the wheels and half a cell: the four circles keep clear of blocked cells at every state and on the braking path (the wheels' sweep when turning; docs/planner.md "Footprint")
  stop_reaction_s: 0.3  # [s] the stop constraint brakes this long after each probed state (command period, drive response): measured on the bench's Warthog (docs/sim.md "The body's reach and braking in time")
  unknown_stop_m: 0  # [m] braking bound into the sensor's shadow (map.shadow_range_m); 0: off (not measured on this robot; docs/sim.md "The crest: braking within sight")
  straight_noise_share: 0  # share of the rollouts driven straight at the mean's speed; 0: each wheel on its own
  stop_checks: true  # the stop constraint: braking paths keep clear of blocked cells (false: default MPPI, the paper's baselines)

vehicle:
  length_m: 1.52
  width_m: 1.38
  track_width_m: 1.1
  track_slip_factor: 2.2  # the Warthog body of the bench (drivetrain inertia, rockers) turns at 0.47-0.51 of (v_r - v_l) / track on warthog-cones25 (tests/sim RobotConfigTurns); the real robot: measure it
  cog_height_m: 0.5
  max_wheel_speed_mps: 3.0   # hardware limit used in the paper (platform: 5)
  max_wheel_accel_mps2: 3.0
  max_wheel_decel_mps2: 5.0  # [m/s^2] braking, as the bench's Warthog body follows it (tests/sim SimVehicle.BrakesAsTheSimRobotConfigModels); the real robot: measure it
  max_downhill_decel_mps2: 1.0  # [m/s^2] braking down a slope of risk.turn_slope_min_deg or more (the bench's Warthog brakes at 1.1-1.8 backing down 30 deg)
  max_lateral_accel_mps2: 1.5  # [m/s^2] grip: the bench's Warthog slips sideways beyond it (docs/sim.md "Grip: a lateral limit"); the real robot on its ground: measure it

risk:
  max_slope_deg: 45.0        # lambda1
  turn_slope_min_deg: 15.0   # xi_min
  max_heading_dev_deg: 30.0  # lambda2
  tip_safety_factor: 1.0     # lambda3
  slope_max_side_diff_mps: 0.2  # [m/s] largest |v_r - v_l| where xi >= xi_min (no turning on slopes, the paper's text), as config/sim.yaml
  unknown_slope_reach_m: 0  # [m] unknown cells this near the robot take the slope it stands on; 0: off (not measured on this robot)
  unknown_slope_rule: no_pivot  # what that slope forbids there: heading (all the slope rules) or no_pivot
  slope_turn_sampling: project  # on a slope inside the heading band each sample keeps its speed and takes the mean plan's side difference, clamped to slope_max_side_diff_mps (reject: samples beyond it are infeasible, and almost none that climbs stays feasible; docs/planner.md "Turning on slopes: projected samples")
  heading_rule: climb  # where lambda2 and the side bound hold: climb (the slope along the heading is xi_min or more: a traverse along a side slope is free) or slope (every cell of xi >= xi_min; docs/planner.md "Where the heading rule holds")

lidar:
  model: vlp32c
  bind_address: 0.0.0.0
  data_port: 2368
  position_port: 8308
  allowed_sources: [192.168.131.20]
  calibration_file: ""
  metadata_file: ""
  cut_angle_deg: 0.0
  slice_deg: 90.0
  min_range_m: 0.9           # masks self-hits on the chassis
  max_range_m: 100.0
  receive_buffer_bytes: 20971520
  extrinsics:
    x_m: 0.3
    y_m: 0.0
    z_m: 0.85
    roll_deg: 0.0
    pitch_deg: 0.0
    yaw_deg: 0.0
  source: udp  # where packets come from: live UDP or a pcap
  pcap_file: ""  # capture to replay (source pcap)
  replay_rate: 1  # pcap pace: 1 recorded rate, 0 as fast as possible
  recv_batch: 64  # datagrams per recvmmsg call
  poll_timeout_ms: 100  # [ms] a UDP poll returns idle after this long without packets
  check_product_byte: true  # drop packets whose product byte / profile is not the model's (false: count only)

can:
  transport: socketcan
  interface: can0
  socket_path: /tmp/ramp-can.sock
  protocol: cia402
  left_node_id: 1
  right_node_id: 2
  counts_per_mps: 1000.0
  command_timeout_s: 0.25  # [s] the controller's own command watchdog: set it on the controller to this (ramp cannot; the fake drives use it)
  max_wheel_mps: 3.0  # [m/s] commands beyond are clamped
  invert_left: false  # negate the left wheel command
  invert_right: false  # negate the right wheel command
  cia402_mode: profile_velocity  # CiA 402 mode of operation (0x6060)
  velocity_channel: rpdo  # target velocity 0x60FF by RPDO (0x200+node) or expedited SDO
  heartbeat_timeout_s: 0.5  # [s] drive heartbeat missing this long: fault (0 off)
  sdo_timeout_s: 0.1  # [s] SDO answer missing: retry
  state_retry_s: 0.1  # [s] resend NMT / controlword if the drive state does not change
  tpdo_status_base: 384  # statusword TPDO COB-ID minus node id (TPDO1 0x180)
  tpdo_velocity_base: 640  # velocity actual value 0x606C TPDO COB-ID minus node id (TPDO2 0x280)
  tpdo_velocity_offset_B: 0  # [B] byte offset of the int32 velocity in its TPDO
  feedback_counts_per_mps: 0  # [1/(m/s)] drive velocity feedback units per wheel m/s (0: counts_per_mps)
  feedback_timeout_s: 0.2  # [s] measured wheel velocity older than this is stale
  master_node_id: 127  # ramp's node id as NMT master (its heartbeat is 0x700+id)
  master_heartbeat_period_s: 0.05  # [s] ramp's heartbeat period (0 off)
  consumer_heartbeat_timeout_s: 0.25  # [s] drives act on 0x6007 when ramp's heartbeat is missing this long (0x1016; 0 off)
  abort_connection_option: quick_stop  # drive reaction to a lost master heartbeat (0x6007)
  quick_stop_option: quick_stop_ramp  # drive reaction to the controlword's quick stop (0x605A): ramp down at 0x6085, then switch on disabled
  shutdown_option: slow_down_ramp  # drive reaction to Shutdown while enabled (0x605B): ramp down on its slow down ramp (0x6084), not coast
  quick_stop_decel_mps2: 4.0  # [m/s^2] the drives' quick stop deceleration (0x6085, sent as counts_per_mps * this): between watchdog.stop_decel_mps2 and the braking limit vehicle.max_wheel_decel_mps2
  optional_objects: []  # commissioned objects a drive may refuse and still be enabled (none: every one checked)
  fault_reset: automatic  # who clears a drive fault: never, operator, automatic
  fault_reset_max: 3  # automatic fault resets per run before the fault stays
  recovery_backoff_min_s: 0.2  # [s] first retry of a dead CAN link
  recovery_backoff_max_s: 5.0  # [s] longest wait between retries of a dead CAN link
  left_signal:
    can_id: 256  # frame identifier
    extended: false  # 29-bit identifier
    start_bit: 0  # [bit] DBC start bit
    length_bits: 16  # [bit] signal length
    big_endian: false  # Motorola byte order (DBC @0)
    is_signed: true  # two's complement raw value
    scale: 1  # physical = raw * scale + offset
    offset: 0  # physical = raw * scale + offset
    dlc: 8  # [B] frame length
  right_signal:
    can_id: 257  # frame identifier
    extended: false  # 29-bit identifier
    start_bit: 0  # [bit] DBC start bit
    length_bits: 16  # [bit] signal length
    big_endian: false  # Motorola byte order (DBC @0)
    is_signed: true  # two's complement raw value
    scale: 1  # physical = raw * scale + offset
    offset: 0  # physical = raw * scale + offset
    dlc: 8  # [B] frame length

dds:
  enabled: true
  domain_id: 0
  config_uri: file://config/cyclonedds-loopback.xml  # used when CYCLONEDDS_URI is unset
  security:                     # DDS Security (docs/safety.md "Authenticated DDS"; scripts/security makes these): all six or none
    identity_ca: ""
    identity_certificate: ""
    private_key: ""
    permissions_ca: ""
    governance: ""
    permissions: ""
  require_security: false       # true: refuse to start without DDS Security (here or in the Cyclone XML)
  topic_prefix: ramp            # outputs: rt/ramp/map, rt/ramp/plan, ... (docs/topics.md)
  odom_topic: odom              # nav_msgs/Odometry in (best effort: matches any publisher)
  goal_topic: goal_pose         # geometry_msgs/PoseStamped in (RViz 2D Goal Pose, Foxglove)
  cancel_topic: ramp/cancel     # std_msgs/Empty in: drop the goal, controlled stop
  arm_topic: ramp/arm           # std_msgs/Empty in: re-arm after a latched wheel fault
  diagnostics_topic: diagnostics
  odom_frame_id: odom           # frame of odometry and goals; anything else is rejected
  base_frame_id: base_link      # odometry child frame
  odom_max_age_s: 0.5           # [s] stamp vs system clock (ROS 2 time = system time on the robot)
  odom_max_future_skew_s: 0.25   # [s] stamp ahead of the system clock: refused (a future stamp would hold back every real sample)
  odom_writer_policy: first_writer  # the first odometry writer taken is the source; another is refused until it is silent for watchdog.pose_timeout_s
  pose_history_size: 256        # [samples] >= 1 s of odometry for deskew
  goals_enabled: true           # false: goals only from --goal
  goal_max_distance_m: 1000.0   # [m] goals up to this far are taken; beyond the map the planner heads for them, time-to-go on the remaining distance (0: half the map size)
  map_rate_hz: 2.0              # [Hz] OccupancyGrid + terrain (transient-local)
  plan_rate_hz: 10.0            # [Hz] Path + plan steps
  cmd_rate_hz: 20.0             # [Hz] wheel command + TwistStamped
  status_rate_hz: 2.0           # [Hz] status + diagnostics
  qos_depth: 10                 # [samples] keep-last depth
  scan_rate_hz: 0.0             # [Hz] PointCloud2 of the assembled scan, odom frame (0: off)
  scan_decimation: 10           # keep every n-th scan point
  scan_max_points: 20000        # [points] per scan message; the rest is counted, not sent
  rollouts_rate_hz: 0.0         # [Hz] PointCloud2 of sampled MPPI rollouts (0: off)
  rollouts_count: 32            # rollouts per message, evenly spaced over the samples
  rollouts_step_stride: 5       # keep every n-th state of each rollout

tf:
  enabled: true                 # take /tf and /tf_static: goals in any frame connected to odom (map from a localiser)
  topic: tf                     # tf2_msgs/TFMessage in: dynamic transforms (best effort: matches any publisher)
  static_topic: tf_static       # tf2_msgs/TFMessage in: static transforms (transient local, as tf2 publishes)
  history_s: 10.0               # [s] dynamic transforms kept per edge; a goal stamped earlier is refused
  future_tolerance_s: 0.1       # [s] a goal stamped up to this past the newest transform uses the newest
  max_frames: 64                # [frames] the tree holds at most
  edge_samples: 1000            # [samples] per dynamic edge: history_s at the fastest /tf rate (100 Hz)
  lidar_mount_from_tf: false    # true: the LiDAR mount from /tf_static base_link -> lidar_frame_id at start-up
  lidar_frame_id: velodyne      # the LiDAR's frame on /tf_static
  mount_wait_s: 2.0             # [s] start-up waits this long for it, then uses lidar.extrinsics

watchdog:
  pose_timeout_s: 0.2
  lidar_timeout_s: 0.5
  map_timeout_s: 0.5  # [s] no new map this long (a stalled mapper): controlled stop
  goal_timeout_s: 900  # [s] drop a goal not reached this long after it arrived (at least dds.goal_max_distance_m at vehicle.max_wheel_speed_mps: 333 s; 0: never)
  stop_decel_mps2: 2.0  # [m/s^2] controlled stop: stale input, CAN or drive fault, odometry jump (no feasible plan: vehicle.max_wheel_decel_mps2)
  odom_jump_m: 0.5  # [m] pose farther than the wheel speeds allow + this: odometry jump, controlled stop (0: off)
  odom_jump_resume_s: 0.5  # [s] odometry consistent this long after a jump: map cleared, drive on (0: never)
  fault_clear_s: 0.5  # [s] a wheel fault that does not latch clears once its cause has been gone this long
  bus_off_latch_count: 3  # this many CAN bus-offs within bus_off_latch_window_s latch the stop until re-armed
  bus_off_latch_window_s: 10.0  # [s]
  wheel_speed_margin_mps: 0.5  # [m/s] measured wheel speed above vehicle.max_wheel_speed_mps + this: controlled stop
  wheel_mismatch_mps: 1.5  # [m/s] measured wheel speed this far from the command ...
  wheel_mismatch_s: 1.0  # [s] ... for this long: controlled stop (0 m/s: no check)
  on_bench: false  # true only with the wheels off the ground: allows --static-pose with CAN

runtime:
  rt_mode: best-effort       # off | best-effort | strict
  planner_priority: 80       # control thread: planner + CAN read/write (the wheels have no thread)
  mapper_priority: 70
  lidar_priority: 85
  planner_workers_priority: 79  # the planner's TBB workers (0: SCHED_OTHER)
  planner_cpu: -1
  planner_workers_cpu_first: -1  # TBB workers on CPUs first .. first+count-1 (-1: no pinning)
  planner_workers_cpu_count: 0
  mapper_cpu: -1
  io_cpu: -1                 # the LiDAR thread
  cpu_dma_latency_us: 0      # [us] hold /dev/cpu_dma_latency (0: no deep idle; -1: no request)

flight_recorder:
  # The last duration_s of control cycles, kept through a crash or SIGKILL
  # (`ramp recorder FILE`); /var/lib/ramp is the unit's StateDirectory.
  path: /var/lib/ramp/flight-recorder.ring
  duration_s: 300  # [s] 6000 cycles at 20 Hz, 0.8 MB

record:
  path: ""                   # MCAP recording of every output topic and the accepted inputs ("": none; --record FILE)
  max_file_mb: 0             # [MB] begin FILE_1.mcap, FILE_2.mcap, ... past this size (0: one file)
  chunk_kb: 1024             # [KiB] uncompressed messages per zstd chunk
  zstd_level: 3              # zstd level of the chunks (1 fastest .. 19 smallest)
