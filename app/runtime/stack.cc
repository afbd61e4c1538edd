#include "app/runtime/stack.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <thread>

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
  lidar_ = std::make_unique<LidarInput>(hal::LidarDriver::create(settings_.lidar), pool_,
                                        inputs_.last_scan_ns);
  const double telemetry_period_s =
      options_.telemetry && settings_.dds.map_rate_hz > 0.0 ? 1.0 / settings_.dds.map_rate_hz : 0.0;
  mapper_ = std::make_unique<MapperTask>(
      settings_, pool_,
      MapperIo{inputs_.poses, inputs_.static_pose, inputs_.map,
               options_.telemetry ? &inputs_.map_telemetry : nullptr, telemetry_period_s,
               inputs_.clock_mismatch_ns, inputs_.last_scan_stamp_s});
  planner_ = std::make_unique<core::Planner>(settings_.planner, settings_.vehicle, settings_.risk);
  {
    const int cells =
        static_cast<int>(std::lround(settings_.map.size_m / settings_.map.resolution_m));
    planner_->reserve_map(cells, cells);
  }
  if (options_.use_can) wheels_ = hal::make_wheel_command_sink(settings_.can);
  control_ = std::make_unique<ControlTask>(settings_, inputs_, *planner_, wheels_.get());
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
  started_ = true;
}

void Stack::stop() {
  if (!started_) return;
  control_thread_->request_stop();
  control_thread_->join();
  if (wheels_) wheels_->stop(static_cast<double>(rt::monotonic_now_ns()) * 1e-9);
  stop_inputs_.store(true, std::memory_order_release);
  lidar_thread_->join();
  mapper_thread_->join();
  started_ = false;
}

std::string Stack::status_line() const {
  const auto& s = control_->status();
  const auto& m = mapper_->counters();
  const auto& l = lidar_->counters();
  char line[320];
  std::snprintf(line, sizeof(line),
                "%-32s L %+5.2f R %+5.2f m/s | scans %llu slices %llu | map upd %llu free %llu "
                "occ %llu | plans %llu (%d feasible) | overruns %llu",
                drive_state_name(s.state.load()), s.left_mps.load(), s.right_mps.load(),
                static_cast<unsigned long long>(l.scans.load()),
                static_cast<unsigned long long>(l.slices.load()),
                static_cast<unsigned long long>(m.updates.load()),
                static_cast<unsigned long long>(m.free_cells.load()),
                static_cast<unsigned long long>(m.occupied_cells.load()),
                static_cast<unsigned long long>(s.plans.load()), s.feasible_samples.load(),
                static_cast<unsigned long long>(control_thread_->stats().overruns.load()));
  return line;
}

int Stack::run_until_shutdown(double duration_s, double status_period_s) {
  const std::int64_t start = rt::monotonic_now_ns();
  std::int64_t next_status = start + static_cast<std::int64_t>(status_period_s * 1e9);
  std::int64_t ended_at = 0;
  while (!rt::shutdown_requested()) {
    const std::int64_t now = rt::monotonic_now_ns();
    if (duration_s > 0 && now - start >= static_cast<std::int64_t>(duration_s * 1e9)) break;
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
  return 0;
}

std::string Stack::final_report() const {
  std::ostringstream out;
  const auto& st = control_thread_->stats();
  const auto& c = control_->status();
  const auto& m = mapper_->counters();
  const auto& l = lidar_->counters();
  const auto& lc = lidar_->driver().counters();
  out << status_line() << "\n"
      << "lidar: " << l.scans.load() << " scans, " << l.slices.load() << " slices, "
      << l.points.load() << " points; slices dropped " << l.slices_dropped.load()
      << ", points truncated " << l.points_truncated.load() << "\n"
      << "lidar packets: " << lc.packets << " decoded, " << lc.wrong_size << " wrong size, "
      << lc.wrong_source << " wrong source, " << lc.bad_block_flag << " bad block flag, "
      << lc.product_mismatch << " product mismatch, " << lc.azimuth_gaps << " gaps\n"
      << "mapper: " << m.updates.load() << " updates, median "
      << m.update_ns.percentile_ns(0.5) / 1e6 << " ms, max " << m.update_ns.max_ns() / 1e6
      << " ms; ground points " << m.points_ground.load() << ", obstacle points "
      << m.points_obstacle.load() << "\n"
      << "planner: " << c.plans.load() << " plans (" << c.plans_infeasible.load()
      << " infeasible), median " << c.plan_ns.percentile_ns(0.5) / 1e6 << " ms, max "
      << c.plan_ns.max_ns() / 1e6 << " ms; commands unsent (no CAN) " << c.unsent_commands.load()
      << "\n"
      << "control: " << st.cycles.load() << " cycles, overruns " << st.overruns.load()
      << ", skipped periods " << st.skipped_periods.load() << "; wake-up latency p50 "
      << st.wakeup_latency_ns.percentile_ns(0.5) / 1e3 << " us, p99 "
      << st.wakeup_latency_ns.percentile_ns(0.99) / 1e3 << " us, max "
      << st.wakeup_latency_ns.max_ns() / 1e3 << " us\n";
  if (wheels_) {
    const auto& w = wheels_->counters();
    out << "wheels: " << hal::to_string(wheels_->state()) << ", sent " << w.commands_sent
        << ", clamped " << w.clamped << ", non-finite " << w.non_finite << ", send failures "
        << w.send_failures << "\n";
  }
  return out.str();
}

}  // namespace ramp::app
