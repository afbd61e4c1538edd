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

// SIGUSR1: the operator asks to clear a drive fault (can.fault_reset: operator).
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

}  // namespace

Stack::Stack(const Settings& settings, const StackOptions& options)
    : settings_(settings),
      options_(options),
      mode_(to_setup_mode(settings.runtime.rt_mode)),
      inputs_(static_cast<std::size_t>(settings.dds.pose_history_size)),
      pool_(pool_buffers(settings), static_cast<std::size_t>(settings.map.max_points)) {
  // A static pose with live drives is open-loop driving: only on a bench.
  if (options_.static_pose && options_.use_can && !settings_.watchdog.on_bench) {
    throw std::runtime_error(
        "--static-pose with CAN enabled drives open-loop; set watchdog.on_bench: true "
        "(wheels off the ground) or use --no-can");
  }
  gate_ = std::make_unique<InputGate>(settings_, inputs_.poses, inputs_.goal, inputs_.static_pose);
  lidar_ = std::make_unique<LidarInput>(settings_.lidar, pool_, inputs_.last_scan_ns,
                                        options_.loop_recording);
  const double telemetry_period_s =
      options_.telemetry && settings_.dds.map_rate_hz > 0.0 ? 1.0 / settings_.dds.map_rate_hz : 0.0;
  const bool scan_on = options_.telemetry && settings_.dds.scan_rate_hz > 0.0;
  mapper_ = std::make_unique<MapperTask>(
      settings_, pool_,
      MapperIo{inputs_.poses, inputs_.static_pose, inputs_.map,
               options_.telemetry ? &inputs_.map_telemetry : nullptr, telemetry_period_s,
               inputs_.clock_mismatch_ns, inputs_.last_scan_stamp_s, &inputs_.arrivals,
               scan_on ? &inputs_.scan : nullptr, scan_on ? 1.0 / settings_.dds.scan_rate_hz : 0.0,
               settings_.dds.scan_decimation,
               static_cast<std::size_t>(settings_.dds.scan_max_points), &inputs_.map_clears});
  planner_ = std::make_unique<core::Planner>(settings_.planner, settings_.vehicle, settings_.risk);
  // The arena's workers take their priority and CPU set as they join it
  // (the planner's first plan; planner.threads is the arena size).
  planner_workers_ = std::make_unique<rt::TbbWorkerSetup>(
      planner_->arena(), planner_worker_attrs(settings_.runtime), mode_);
  {
    const int cells =
        static_cast<int>(std::lround(settings_.map.size_m / settings_.map.resolution_m));
    planner_->reserve_map(cells, cells);
  }
  // The reconnecting driver: no peer at start-up is "waiting for the drives"
  // (link recovery with back-off), never an exception.
  if (options_.use_can) wheels_ = hal::make_wheel_driver(settings_.can);
  control_ = std::make_unique<ControlTask>(settings_, inputs_, *planner_, wheels_.get(),
                                           options_.telemetry);
  const auto period_ns = static_cast<std::int64_t>(1e9 / settings_.planner.rate_hz);
  control_thread_ = std::make_unique<rt::CyclicThread>(
      rt::ThreadAttrs{.name = "ramp-plan",
                      .cpu = settings_.runtime.planner_cpu,
                      .fifo_priority = settings_.runtime.planner_priority},
      mode_, period_ns, *control_);

  if (options_.static_pose) {
    // One sample at stamp 0 that never ages; real odometry replaces it.
    inputs_.static_pose.store(true);
    const auto& p = *options_.static_pose;
    OdomSample sp;
    sp.pose = planar_pose(p.x_m, p.y_m, p.yaw_rad);
    sp.received_ns = rt::monotonic_now_ns();
    (void)inputs_.poses.push(sp);
  }
  if (options_.goal) {
    inputs_.goal.back() = *options_.goal;
    inputs_.goal.publish();
  }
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
    mapper_thread_ = std::make_unique<rt::RtThread>(
        rt::ThreadAttrs{.name = "ramp-map",
                        .cpu = settings_.runtime.mapper_cpu,
                        .fifo_priority = settings_.runtime.mapper_priority},
        mode_, [this] { mapper_->run(stop_inputs_); });
    lidar_thread_ = std::make_unique<rt::RtThread>(
        rt::ThreadAttrs{.name = "ramp-lidar",
                        .cpu = settings_.runtime.io_cpu,
                        .fifo_priority = settings_.runtime.lidar_priority},
        mode_, [this] { lidar_->run(stop_inputs_); });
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

void Stack::stop() {
  if (!started_) return;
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
      std::fprintf(stderr, "ramp: SIGUSR1: drive fault reset %s\n",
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
