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

// The control cycle starts just after the mapper published the map of the
// newest slice. The lock sits at the publish times' average, and they jitter
// by a few milliseconds with the map update's time: 3 ms after it most maps
// are in before the cycle starts, where half a millisecond left the late half
// of them to wait a whole period (docs/results/benchmarks.md, End to end). A
// period may stretch or shrink by a twentieth, so the cycle stays at
// planner.rate_hz. Once locked, a slice more than a quarter period away from
// the lock (the turn's other slice) is passed over; eight in a row re-lock.
// A slice older than one period is no reference: a silent LiDAR leaves the
// cycle on its grid.
rt::PhaseLockParams slice_phase_lock(std::int64_t period_ns) {
  return {.period_ns = period_ns,
          .offset_ns = 3'000'000,
          .max_step_ns = period_ns / 20,
          .max_event_age_ns = period_ns,
          .lock_window_ns = period_ns / 20,
          .capture_ns = period_ns / 4,
          .relock_events = 8};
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
  if (options_.use_can) wheels_ = hal::make_wheel_driver(settings_.can);
  recorder_ =
      std::make_unique<FlightRecorder>(settings_.flight_recorder, settings_.planner.rate_hz);
  if (!recorder_->problem().empty()) {
    std::fprintf(stderr, "ramp: flight recorder off: %s\n", recorder_->problem().c_str());
  }
  graph_ = build_wiring(settings_, WiringOptions{.telemetry = options_.telemetry,
                                                 .loop_recording = options_.loop_recording,
                                                 .wheels = wheels_.get(),
                                                 .arm = &arm_,
                                                 .recorder = recorder_.get()});
  gate_ = std::make_unique<InputGate>(settings_, std::move(graph_.inputs.poses),
                                      std::move(graph_.inputs.goal),
                                      std::move(graph_.inputs.static_pose), &arm_);
  // The arena's workers take their priority and CPU set as they join it
  // (the planner's first plan; planner.threads is the arena size).
  planner_workers_ = std::make_unique<rt::TbbWorkerSetup>(
      graph_.planner->arena(), planner_worker_attrs(settings_.runtime), mode_);
  control_thread_ = std::make_unique<rt::CyclicThread>(
      graph_.control->thread_attrs(), mode_, graph_.control->period_ns(), *graph_.control);
  control_thread_->lock_phase(std::move(graph_.mapped_ns),
                              slice_phase_lock(graph_.control->period_ns()));
  telemetry_ports_ = std::move(graph_.telemetry);
  apply_presets();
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
    mapper_thread_ = std::make_unique<rt::RtThread>(graph_.mapper->thread_attrs(), mode_,
                                                    [this] { graph_.mapper->run(stop_inputs_); });
    lidar_thread_ = std::make_unique<rt::RtThread>(graph_.lidar->thread_attrs(), mode_,
                                                   [this] { graph_.lidar->run(stop_inputs_); });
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
  const ControlStatus& st = graph_.control->status();
  if (st.left_mps.load(std::memory_order_relaxed) == 0.0 &&
      st.right_mps.load(std::memory_order_relaxed) == 0.0) {
    return;
  }
  graph_.control->request_shutdown();
  const double stop_s = settings_.vehicle.max_wheel_speed_mps / settings_.watchdog.stop_decel_mps2;
  const std::int64_t deadline =
      rt::monotonic_now_ns() + static_cast<std::int64_t>((stop_s + 0.5) * 1e9);
  while (!graph_.control->ramped_down() && rt::monotonic_now_ns() < deadline) {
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
  if (graph_.lidar->counters().read_error.load(std::memory_order_acquire)) {
    failure_ = "LiDAR read error: " + graph_.lidar->error();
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
    if (options_.stop_at_end_of_recording && graph_.lidar->counters().ended.load()) {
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
