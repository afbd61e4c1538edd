#include "app/runtime/stack.hpp"

#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "app/runtime/exit_code.hpp"
#include "app/runtime/pose_provider.hpp"
#include "ramp/rt/monotonic_clock.hpp"
#include "ramp/rt/shutdown_signal.hpp"

namespace ramp::app {
namespace {

rt::SetupMode to_setup_mode(RtMode m) {
  switch (m) {
    case RtMode::kOff:
      return rt::SetupMode::kOff;
    case RtMode::kBestEffort:
      return rt::SetupMode::kBestEffort;
    case RtMode::kStrict:
      return rt::SetupMode::kStrict;
  }
  return rt::SetupMode::kBestEffort;
}

// Slices of one turn at the configured slice width, plus slack for a mapper
// that falls a turn behind.
std::size_t pool_buffers(const Settings& s) {
  return static_cast<std::size_t>(2.0 * 360.0 / s.lidar.slice_deg) + 4;
}

// SIGUSR1: the operator asks to clear a drive fault (can.fault_reset:
// operator) and to re-arm after a latched fault. The handler only sets a flag.
std::atomic<bool> fault_reset_signal{false};
extern "C" void on_sigusr1(int /*sig*/) { fault_reset_signal.store(true); }

rt::WorkerAttrs planner_worker_attrs(const RuntimeParams& r) {
  rt::WorkerAttrs a;
  a.name = "ramp-plan-w";
  a.fifo_priority = r.planner_workers_priority;
  if (r.planner_workers_cpu_first >= 0) {
    for (int i = 0; i < r.planner_workers_cpu_count; ++i) {
      a.cpus.push_back(r.planner_workers_cpu_first + i);
    }
  }
  return a;
}

// Both ends of a viewing output, or two unconnected ends when it is off.
template <class T>
rt::MailboxEnds<T> mailbox_if(bool on) {
  return on ? rt::make_mailbox<T>() : rt::MailboxEnds<T>{};
}

}  // namespace

Stack::Stack(const Settings& settings, const StackOptions& options)
    : settings_(settings), options_(options), mode_(to_setup_mode(settings.runtime.rt_mode)) {
  // A static pose with live drives is open-loop driving: only on a bench.
  if (options_.static_pose && options_.use_can && !settings_.watchdog.on_bench) {
    throw std::runtime_error(
        "--static-pose with CAN enabled drives open-loop; set watchdog.on_bench: true "
        "(wheels off the ground) or use --no-can");
  }
  const DdsParams& dds = settings_.dds;
  const bool views = options_.telemetry;
  // The channels, one line each: writer -> reader(s).
  auto slices = make_slice_pool(pool_buffers(settings_),  // LiDAR -> mapper
                                static_cast<std::size_t>(settings_.map.max_points));
  auto scan_ns = rt::make_value<std::int64_t>(0);  // LiDAR -> control (LiDAR watchdog)
  auto poses = make_pose_history(                  // odometry -> mapper, control
      static_cast<std::size_t>(dds.pose_history_size));
  auto static_pose = rt::make_value<bool>(false);      // odometry -> mapper, control
  auto goal = rt::make_mailbox<Goal>();                // goal input -> control
  auto map = rt::make_mailbox<MapSnapshot>();          // mapper -> control
  auto mismatch_ns = rt::make_value<std::int64_t>(0);  // mapper -> control (clock watchdog)
  auto arrivals = make_slice_arrivals();               // mapper -> control (e2e timing)
  auto map_clears = rt::make_value<std::uint64_t>(0);  // control -> mapper (odometry jump)
  auto scan_stamp = rt::make_value<double>(0.0);       // mapper -> status
  auto map_view = mailbox_if<MapSnapshot>(views && dds.map_rate_hz > 0.0);     // -> telemetry
  auto scan_view = mailbox_if<ScanSnapshot>(views && dds.scan_rate_hz > 0.0);  // -> telemetry
  auto control_view = mailbox_if<ControlSnapshot>(views);                      // -> telemetry
  auto rollouts_view = mailbox_if<RolloutSnapshot>(views && dds.rollouts_rate_hz > 0.0);

  // The tasks, each given exactly its ends.
  gate_ = std::make_unique<InputGate>(settings_, std::move(poses.writer), std::move(goal.writer),
                                      std::move(static_pose.writer), &arm_);
  lidar_ =
      std::make_unique<LidarInput>(settings_.lidar, settings_.runtime, std::move(slices.writer),
                                   std::move(scan_ns.writer), options_.loop_recording);
  mapper_ = std::make_unique<MapperTask>(
      settings_, MapperPorts{.slices = std::move(slices.reader),
                             .poses = poses.reader.another(),
                             .static_pose = static_pose.reader.another(),
                             .map = std::move(map.writer),
                             .clock_mismatch_ns = std::move(mismatch_ns.writer),
                             .last_scan_stamp_s = std::move(scan_stamp.writer),
                             .arrivals = std::move(arrivals.writer),
                             .map_telemetry = std::move(map_view.writer),
                             .scan = std::move(scan_view.writer),
                             .map_clears = std::move(map_clears.reader)});
  make_planner_and_wheels();
  recorder_ =
      std::make_unique<FlightRecorder>(settings_.flight_recorder, settings_.planner.rate_hz);
  if (!recorder_->problem().empty()) {
    std::fprintf(stderr, "ramp: flight recorder off: %s\n", recorder_->problem().c_str());
  }
  control_ =
      std::make_unique<ControlTask>(settings_,
                                    ControlPorts{.poses = std::move(poses.reader),
                                                 .static_pose = std::move(static_pose.reader),
                                                 .goal = std::move(goal.reader),
                                                 .map = std::move(map.reader),
                                                 .last_scan_ns = std::move(scan_ns.reader),
                                                 .clock_mismatch_ns = std::move(mismatch_ns.reader),
                                                 .arrivals = std::move(arrivals.reader),
                                                 .telemetry = std::move(control_view.writer),
                                                 .rollouts = std::move(rollouts_view.writer),
                                                 .map_clears = std::move(map_clears.writer),
                                                 .arm = &arm_,
                                                 .recorder = recorder_.get()},
                                    *planner_, wheels_.get());
  control_thread_ = std::make_unique<rt::CyclicThread>(control_->thread_attrs(), mode_,
                                                       control_->period_ns(), *control_);
  last_scan_stamp_s_ = std::move(scan_stamp.reader);
  telemetry_ports_ = TelemetryPorts{std::move(control_view.reader), std::move(map_view.reader),
                                    std::move(scan_view.reader), std::move(rollouts_view.reader)};

  apply_presets();
}

void Stack::make_planner_and_wheels() {
  planner_ = std::make_unique<core::Planner>(settings_.planner, settings_.vehicle, settings_.risk);
  // The arena's workers take their priority and CPU set as they join it
  // (the planner's first plan; planner.threads is the arena size).
  planner_workers_ = std::make_unique<rt::TbbWorkerSetup>(
      planner_->arena(), planner_worker_attrs(settings_.runtime), mode_);
  const int cells =
      static_cast<int>(std::lround(settings_.map.size_m / settings_.map.resolution_m));
  planner_->reserve_map(cells, cells);
  // The reconnecting driver: no peer at start-up is "waiting for the drives"
  // (link recovery with back-off), never an exception.
  if (options_.use_can) wheels_ = hal::make_wheel_driver(settings_.can);
}

// A parked robot (replay, bench): one sample at stamp 0 that never ages; a
// goal from the command line.
void Stack::apply_presets() {
  if (options_.static_pose) {
    const auto& p = *options_.static_pose;
    OdomSample sp;
    sp.pose = planar_pose(p.x_m, p.y_m, p.yaw_rad);
    sp.received_ns = rt::monotonic_now_ns();
    gate_->preset_static_pose(sp);
  }
  if (options_.goal) gate_->preset_goal(*options_.goal);
}

TelemetryPorts Stack::take_telemetry_ports() {
  if (!options_.telemetry) throw std::logic_error("the stack was built without telemetry");
  if (!telemetry_ports_) throw std::logic_error("the telemetry ends were handed out already");
  TelemetryPorts p = std::move(*telemetry_ports_);
  telemetry_ports_.reset();
  return p;
}

Stack::~Stack() { stop(); }

void Stack::start() {
  (void)rt::setup_process_memory(mode_);
  if (settings_.runtime.cpu_dma_latency_us >= 0 && mode_ != rt::SetupMode::kOff) {
    dma_latency_.emplace(settings_.runtime.cpu_dma_latency_us, mode_);
  }
  struct sigaction sa {};
  sa.sa_handler = on_sigusr1;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGUSR1, &sa, nullptr);
  try {
    mapper_thread_ = std::make_unique<rt::RtThread>(mapper_->thread_attrs(), mode_,
                                                    [this] { mapper_->run(stop_inputs_); });
    lidar_thread_ = std::make_unique<rt::RtThread>(lidar_->thread_attrs(), mode_,
                                                   [this] { lidar_->run(stop_inputs_); });
    control_thread_->start();
  } catch (...) {
    // A strict set-up refused: the threads already running must end too.
    stop_inputs_.store(true, std::memory_order_release);
    lidar_thread_.reset();
    mapper_thread_.reset();
    throw;
  }
  started_ = true;
}

// SIGTERM / systemctl stop is a stop category 1: the wheels ramp down at
// watchdog.stop_decel_mps2 under power (reason "shutdown"), and only then
// are the drives shut down. Bounded: the time a stop from the top speed
// takes, and half a second for the cycles around it. Wheels already told
// zero have nothing to ramp: the drives are shut down at once.
void Stack::ramp_down() noexcept {
  const ControlStatus& st = control_->status();
  if (st.left_mps.load(std::memory_order_relaxed) == 0.0 &&
      st.right_mps.load(std::memory_order_relaxed) == 0.0) {
    return;
  }
  control_->request_shutdown();
  const double stop_s = settings_.vehicle.max_wheel_speed_mps / settings_.watchdog.stop_decel_mps2;
  const std::int64_t deadline =
      rt::monotonic_now_ns() + static_cast<std::int64_t>((stop_s + 0.5) * 1e9);
  while (!control_->ramped_down() && rt::monotonic_now_ns() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void Stack::stop() {
  if (!started_) return;
  ramp_down();
  control_thread_->request_stop();
  control_thread_->join();
  // Zero velocity, drives disabled (the master heartbeat stops with us).
  if (wheels_) wheels_->deactivate(static_cast<double>(rt::monotonic_now_ns()) * 1e-9);
  stop_inputs_.store(true, std::memory_order_release);
  lidar_thread_->join();
  mapper_thread_->join();
  started_ = false;
}

void Stack::refresh_runtime_counters() noexcept {
  runtime_counters_.planner_workers_configured.set(planner_workers_->workers_configured());
  runtime_counters_.planner_worker_refusals.set(planner_workers_->refusals());
  runtime_counters_.cpu_dma_latency_granted.set(dma_latency_ && dma_latency_->granted() ? 1 : 0);
}

// Main thread, every 10 ms: what ends the run with a failure.
int Stack::check_failures() {
  if (lidar_->counters().read_error.load(std::memory_order_acquire)) {
    failure_ = "LiDAR read error: " + lidar_->error();
    return kExitLidarError;
  }
  if (wheels_) {
    if (fault_reset_signal.exchange(false)) {
      arm_.request();
      std::fprintf(stderr, "ramp: SIGUSR1: re-arm requested, drive fault reset %s\n",
                   wheels_->request_fault_reset() ? "requested" : "refused by can.fault_reset");
    }
    // A fault the policy will not clear keeps the robot stopped for good:
    // exit, so the supervisor restarts us (and a person hears of it).
    const bool standing = wheels_->wheel_phase() == hal::WheelPhase::kFault &&
                          wheels_->counters().fault_resets_refused.load() > 0 &&
                          settings_.can.fault_reset != hal::FaultResetPolicy::kOperator;
    if (standing) {
      failure_ = "CAN failure: " + wheel_text() + " (can.fault_reset leaves it standing)";
      return kExitCanFailure;
    }
  }
  // Strict: a TBB worker refused its set-up fails the run like a thread would.
  if (mode_ == rt::SetupMode::kStrict) planner_workers_->throw_if_refused();
  return kExitOk;
}

int Stack::run_until_shutdown(double duration_s, double status_period_s) {
  const std::int64_t start = rt::monotonic_now_ns();
  std::int64_t next_status = start + static_cast<std::int64_t>(status_period_s * 1e9);
  std::int64_t ended_at = 0;
  int rc = kExitOk;
  while (!rt::shutdown_requested()) {
    const std::int64_t now = rt::monotonic_now_ns();
    refresh_runtime_counters();
    if (duration_s > 0 && now - start >= static_cast<std::int64_t>(duration_s * 1e9)) break;
    rc = check_failures();
    if (rc != kExitOk) break;
    if (options_.stop_at_end_of_recording && lidar_->counters().ended.load()) {
      // Let the mapper drain and the planner see the last map for a few cycles.
      if (ended_at == 0) ended_at = now;
      if (now - ended_at > 500'000'000) break;
    }
    if (status_period_s > 0 && now >= next_status) {
      std::fprintf(stdout, "%s\n", status_line().c_str());
      std::fflush(stdout);
      next_status += static_cast<std::int64_t>(status_period_s * 1e9);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  refresh_runtime_counters();
  return rc;
}

}  // namespace ramp::app
