#include "app/dds/telemetry.hpp"

#include <cmath>
#include <cstring>
#include <ctime>

#include "app/dds/output_topics.hpp"
#include "app/dds/ros_convert.hpp"
#include "app/record/ros2msg.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app::dds {
namespace {

std::int64_t period_of(double hz) noexcept {
  return hz > 0.0 ? static_cast<std::int64_t>(1e9 / hz) : 0;
}

template <class Seq, class T>
void point_seq(Seq& seq, T* buffer, std::size_t capacity) noexcept {
  seq._buffer = buffer;
  seq._maximum = static_cast<std::uint32_t>(capacity);
  seq._length = 0;
  seq._release = false;
}

// PointCloud2 layouts (little-endian, height 1). FLOAT32 = 7, UINT32 = 6.
sensor_msgs_msg_dds__PointField_ kScanFields[] = {{const_cast<char*>("x"), 0, 7, 1},
                                                  {const_cast<char*>("y"), 4, 7, 1},
                                                  {const_cast<char*>("z"), 8, 7, 1},
                                                  {const_cast<char*>("intensity"), 12, 7, 1}};
constexpr std::uint32_t kScanStep = 16;
static_assert(sizeof(ScanPoint) == kScanStep, "ScanPoint is the scan cloud's point layout");
// cost: the rollout's total, -1 for an infeasible one (a colour map needs finite values).
sensor_msgs_msg_dds__PointField_ kRolloutFields[] = {
    {const_cast<char*>("x"), 0, 7, 1},
    {const_cast<char*>("y"), 4, 7, 1},
    {const_cast<char*>("z"), 8, 7, 1},
    {const_cast<char*>("cost"), 12, 7, 1},
    {const_cast<char*>("rollout_index"), 16, 6, 1}};
constexpr std::uint32_t kRolloutStep = 20;

// Accounts for the publications since the last take: all but the one taken were overwritten.
void count_drops(std::uint64_t published, std::uint64_t& seen, rt::Counter& dropped) noexcept {
  if (published > seen + 1) dropped += published - seen - 1;
  seen = published;
}

template <std::size_t N>
void cloud(sensor_msgs_msg_dds__PointCloud2_& c, sensor_msgs_msg_dds__PointField_ (&fields)[N],
           std::uint32_t step, std::vector<std::uint8_t>& bytes, std::size_t points) noexcept {
  c.height = 1;
  c.width = static_cast<std::uint32_t>(points);
  point_seq(c.fields, fields, N);
  c.fields._length = N;
  c.is_bigendian = false;
  c.point_step = step;
  c.row_step = step * c.width;
  point_seq(c.data, bytes.data(), bytes.size());
  c.data._length = c.row_step;
  c.is_dense = true;
}

}  // namespace

bool Telemetry::Stream::due(std::int64_t now_ns) noexcept {
  if (period_ns == 0 || ep.entity <= 0 || now_ns < next_ns) return false;
  next_ns = now_ns + period_ns;
  return true;
}

Telemetry::Telemetry(const Participant& p, const Stack& stack, TelemetryPorts ports,
                     rt::RingReader<InputSample> inputs)
    : stack_(stack), in_(std::move(ports)), inputs_(std::move(inputs)) {
  report_.set_security(security_mode_name(p.security()));
  const Settings& s = stack.settings();
  const auto& d = s.dds;
  if (!s.record.path.empty()) {
    recorder_ = std::make_unique<record::Recorder>(s.record, counters_.record);
    for (const RecordedInputTopic& in : kRecordedInputs) {
      input_channels_[static_cast<std::size_t>(in.input)] =
          recorder_->add_topic(in.type, d.*in.topic);
    }
  }
  frame_ = d.odom_frame_id;
  // Every writer is transient-local: Foxglove's ROS 2 reader (@foxglove/ros2)
  // requests it and DDS never matches such a reader with a volatile writer;
  // volatile readers (the ROS 2 default) are served by it as well. The maps
  // keep depth 1, so a late subscriber gets the newest map at once.
  const QosSpec stream{.reliable = true, .transient_local = true, .depth = d.qos_depth};
  const QosSpec latched{.reliable = true, .transient_local = true, .depth = 1};
  const auto writer = [&](Output id) {
    const OutputTopic& t = output_topic(id);
    return output(p, t.type, output_topic_name(d, t), t.latched ? latched : stream);
  };
  map_ = {writer(Output::kMap), period_of(d.map_rate_hz)};
  terrain_ = {writer(Output::kTerrain), period_of(d.map_rate_hz)};
  terrain_grid_ = {writer(Output::kTerrainGrid), period_of(d.map_rate_hz)};
  plan_ = {writer(Output::kPlan), period_of(d.plan_rate_hz)};
  plan_steps_ = {writer(Output::kPlanSteps), period_of(d.plan_rate_hz)};
  cmd_ = {writer(Output::kCmd), period_of(d.cmd_rate_hz)};
  twist_ = {writer(Output::kCmdTwist), period_of(d.cmd_rate_hz)};
  status_ = {writer(Output::kStatus), period_of(d.status_rate_hz)};
  diagnostics_ = {writer(Output::kDiagnostics), period_of(d.status_rate_hz)};
  const int cells = static_cast<int>(std::lround(s.map.size_m / s.map.resolution_m));
  const auto n = static_cast<std::size_t>(cells) * static_cast<std::size_t>(cells);
  occupancy_.resize(n);
  elevation_.resize(n);
  slope_.resize(n);
  grid_bytes_.resize(n * kTerrainGridCellBytes);
  if (in_.scan.connected()) {
    scan_ = writer(Output::kScan);
    scan_bytes_.resize(static_cast<std::size_t>(d.scan_max_points) * kScanStep);
  }
  if (in_.rollouts.connected()) {
    rollouts_ = writer(Output::kRollouts);
    // The control task sized the slots (planner.samples may cap rollouts_count).
    rollout_bytes_.resize(in_.rollouts.front().points.size() * kRolloutStep);
  }
  path_poses_.resize(ControlSnapshot::kMaxPlanSteps);
  plan_steps_buf_.resize(ControlSnapshot::kMaxPlanSteps);
}

Telemetry::~Telemetry() { stop(); }

void Telemetry::start() {
  thread_ = std::thread([this] {
    while (!stop_.load(std::memory_order_acquire)) {
      step(rt::monotonic_now_ns());
      // 10 ms: twice per control period at 20 Hz; a snapshot missed is counted.
      rt::sleep_until_ns(rt::monotonic_now_ns() + 10'000'000);
    }
  });
}

void Telemetry::stop() noexcept {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  if (recorder_) recorder_->close();
}

Endpoint Telemetry::output(const Participant& p, const dds_topic_descriptor_t* type,
                           const std::string& ros_name, const QosSpec& qos) {
  const Endpoint ep = make_writer(p, type, ros_name, qos);
  if (recorder_) {
    // record() takes the log time from the stamp every output begins with:
    // a std_msgs/Header, or a foxglove_msgs type's timestamp and frame_id
    // (the same bytes).
    const std::string def = record::ros2msg_definition(record::ros_type_name(type->m_typename));
    if (def.rfind("std_msgs/Header header\n", 0) != 0 &&
        def.rfind("builtin_interfaces/Time timestamp\nstring frame_id\n", 0) != 0) {
      throw std::invalid_argument("record: " + ros_name + " has no header to stamp it");
    }
    recorded_.push_back({ep.entity, type, recorder_->add_topic(type, ros_name)});
  }
  return ep;
}

void Telemetry::write(const Endpoint& ep, const void* msg) noexcept {
  ++counters_.writes;
  if (dds_write(ep.entity, msg) < 0) ++counters_.write_failures;
  if (recorder_) record(ep, msg);
}

void Telemetry::record(const Endpoint& ep, const void* msg) noexcept {
  for (const RecordedOutput& r : recorded_) {
    if (r.writer != ep.entity) continue;
    const auto* header = static_cast<const std_msgs_msg_dds__Header_*>(msg);
    recorder_->write_sample(r.channel, r.type, msg, to_seconds(header->stamp),
                            rt::monotonic_now_ns());
    return;
  }
}

void Telemetry::record_inputs() noexcept {
  while (const InputSample* in = inputs_.front()) {
    recorder_->write_cdr(input_channels_[static_cast<std::size_t>(in->input)], in->cdr.data(),
                         in->size, in->stamp_s, rt::monotonic_now_ns());
    inputs_.pop();
  }
}

void Telemetry::step(std::int64_t now_ns) noexcept {
  bool fresh = false;
  if (in_.control.try_take()) {
    const std::uint64_t cycle = in_.control.front().cycle;
    if (last_cycle_ != 0 && cycle > last_cycle_ + 1) {
      counters_.snapshots_dropped += cycle - last_cycle_ - 1;
    }
    last_cycle_ = cycle;
    ++counters_.snapshots_taken;
    fresh = true;
  }
  const ControlSnapshot& snap = in_.control.front();
  if (fresh) {
    if (cmd_.due(now_ns)) publish_cmd(snap);
    if (snap.plan_steps > 0 && plan_.due(now_ns)) publish_plan(snap);
  }
  // The mapper already limits its copies to dds.map_rate_hz.
  if (in_.map.connected() && in_.map.try_take()) publish_map(in_.map.front());
  if (last_cycle_ != 0 && status_.due(now_ns)) publish_status(snap);
  if (scan_.entity > 0 && in_.scan.try_take()) {
    count_drops(in_.scan.published(), scans_seen_, counters_.scans_dropped);
    publish_scan(in_.scan.front());
  }
  if (rollouts_.entity > 0 && in_.rollouts.try_take()) {
    count_drops(in_.rollouts.published(), rollouts_seen_, counters_.rollouts_dropped);
    publish_rollouts(in_.rollouts.front());
  }
  if (recorder_ && inputs_.connected()) record_inputs();
}

double Telemetry::cycle_time_s(double odom_stamp_s) const noexcept {
  double t_s = odom_stamp_s > 0.0 ? odom_stamp_s : stack_.last_scan_stamp_s();
  if (!(t_s > 0.0)) {
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    t_s = static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  return t_s;
}

void Telemetry::publish_scan(const ScanSnapshot& s) noexcept {
  const std::size_t n = std::min(s.count, scan_bytes_.size() / kScanStep);
  std::memcpy(scan_bytes_.data(), s.points.data(), n * kScanStep);
  sensor_msgs_msg_dds__PointCloud2_ c{};
  c.header = {to_time(s.scan_start_s), frame_.data()};
  cloud(c, kScanFields, kScanStep, scan_bytes_, n);
  write(scan_, &c);
  ++counters_.scans_written;
}

void Telemetry::publish_rollouts(const RolloutSnapshot& r) noexcept {
  const std::size_t n = std::min(r.count, rollout_bytes_.size() / kRolloutStep);
  for (std::size_t i = 0; i < n; ++i) {
    const core::RolloutPoint& p = r.points[i];
    const float v[4] = {p.x_m, p.y_m, 0.0f, std::isfinite(p.cost) ? p.cost : -1.0f};
    std::memcpy(rollout_bytes_.data() + i * kRolloutStep, v, sizeof v);
    std::memcpy(rollout_bytes_.data() + i * kRolloutStep + sizeof v, &p.rollout, 4);
  }
  sensor_msgs_msg_dds__PointCloud2_ c{};
  c.header = {to_time(cycle_time_s(r.odom_stamp_s)), frame_.data()};
  cloud(c, kRolloutFields, kRolloutStep, rollout_bytes_, n);
  write(rollouts_, &c);
  ++counters_.rollouts_written;
}

void Telemetry::publish_map(const MapSnapshot& map) noexcept {
  nav_msgs_msg_dds__OccupancyGrid_ grid{};
  grid.header.stamp = to_time(map.newest_stamp_s);
  grid.header.frame_id = frame_.data();
  encode_map_info(map, grid.info);
  point_seq(grid.data, occupancy_.data(), occupancy_.size());
  if (!encode_occupancy(map, grid.data)) {
    ++counters_.write_failures;
    return;
  }
  write(map_.ep, &grid);
  ++counters_.maps_written;

  ramp_msgs_msg_dds__TerrainGrid_ t{};
  t.header = grid.header;
  t.info = grid.info;
  const std::size_t n = std::min(map.elevation_m.size(), elevation_.size());
  for (std::size_t i = 0; i < n; ++i) {
    elevation_[i] = map.elevation_m[i];
    slope_[i] = map.slope_rad[i];
  }
  point_seq(t.elevation_m, elevation_.data(), elevation_.size());
  point_seq(t.slope_rad, slope_.data(), slope_.size());
  t.elevation_m._length = t.slope_rad._length = static_cast<std::uint32_t>(n);
  write(terrain_.ep, &t);

  foxglove_msgs_msg_dds__Grid_ g{};
  g.timestamp = grid.header.stamp;
  g.frame_id = grid.header.frame_id;
  if (!encode_terrain_grid(map, grid_bytes_, g)) {
    ++counters_.write_failures;
    return;
  }
  write(terrain_grid_.ep, &g);
}

void Telemetry::publish_cmd(const ControlSnapshot& s) noexcept {
  std_msgs_msg_dds__Header_ h{to_time(cycle_time_s(s.odom_stamp_s)), frame_.data()};
  ramp_msgs_msg_dds__WheelCommand_ c{
      h, s.left_mps, s.right_mps, s.sent, static_cast<std::uint8_t>(s.state), s.cycle};
  write(cmd_.ep, &c);
  // The same command as a body twist (REP-103: x forward, z up), base_link.
  // The planner's skid-steer model: omega = (right - left) / B_eff.
  const auto& v = stack_.settings().vehicle;
  const double track_m = v.track_width_m * v.track_slip_factor;
  geometry_msgs_msg_dds__TwistStamped_ t{};
  t.header = h;
  t.header.frame_id = const_cast<char*>(stack_.settings().dds.base_frame_id.c_str());
  t.twist.linear.x = 0.5 * (s.left_mps + s.right_mps);
  t.twist.angular.z = track_m > 0.0 ? (s.right_mps - s.left_mps) / track_m : 0.0;
  write(twist_.ep, &t);
}

void Telemetry::publish_plan(const ControlSnapshot& s) noexcept {
  const std::size_t n = std::min<std::size_t>(s.plan_steps, path_poses_.size());
  const double t0_s = cycle_time_s(s.odom_stamp_s);
  std_msgs_msg_dds__Header_ h{to_time(t0_s), frame_.data()};
  for (std::size_t i = 0; i < n; ++i) {
    const PlanStepSnapshot& p = s.plan[i];
    auto& ps = path_poses_[i];
    ps.header = {to_time(t0_s + p.t_s), frame_.data()};
    ps.pose.position = {p.x_m, p.y_m, 0.0};
    ps.pose.orientation = yaw_quaternion(p.yaw_rad);
    plan_steps_buf_[i] = {p.t_s, p.x_m, p.y_m, p.yaw_rad, p.v_mps, p.cell};
  }
  nav_msgs_msg_dds__Path_ path{};
  path.header = h;
  point_seq(path.poses, path_poses_.data(), path_poses_.size());
  path.poses._length = static_cast<std::uint32_t>(n);
  write(plan_.ep, &path);

  ramp_msgs_msg_dds__Plan_ plan{};
  plan.header = h;
  plan.status = s.plan_status;
  plan.reaches_goal = s.reaches_goal;
  plan.time_to_reach_s = s.time_to_reach_s;
  plan.feasible_samples = s.feasible_samples;
  point_seq(plan.steps, plan_steps_buf_.data(), plan_steps_buf_.size());
  plan.steps._length = static_cast<std::uint32_t>(n);
  write(plan_steps_.ep, &plan);
}

void Telemetry::publish_status(const ControlSnapshot& s) noexcept {
  // The report builds strings: this thread may allocate, the control path never does.
  try {
    ramp_msgs_msg_dds__Status_ st{};
    const builtin_interfaces_msg_dds__Time_ stamp = to_time(cycle_time_s(s.odom_stamp_s));
    report_.build_status(stack_, counters_, s, stamp, st);
    write(status_.ep, &st);
    diagnostic_msgs_msg_dds__DiagnosticArray_ diag{};
    report_.build_diagnostics(stack_, counters_, s, stamp, diag);
    write(diagnostics_.ep, &diag);
  } catch (...) {
    ++counters_.write_failures;
  }
}

}  // namespace ramp::app::dds
