#include "app/runtime/stack.hpp"

#include <cstdio>
#include <sstream>
#include <thread>

#include "ramp/rt/monotonic_clock.hpp"
#include "ramp/rt/shutdown_signal.hpp"

namespace ramp::app {
namespace {

rt::SetupMode to_setup_mode(RtMode m) {
  switch (m) {
    case RtMode::kOff: return rt::SetupMode::kOff;
    case RtMode::kBestEffort: return rt::SetupMode::kBestEffort;
    case RtMode::kStrict: return rt::SetupMode::kStrict;
  }
  return rt::SetupMode::kBestEffort;
}

}  // namespace

Stack::Stack(const Settings& settings)
    : settings_(settings), mode_(to_setup_mode(settings.runtime.rt_mode)) {
  control_ = std::make_unique<ControlTask>(settings_, inputs_, nullptr);
  const auto period_ns = static_cast<std::int64_t>(1e9 / settings_.planner.rate_hz);
  control_thread_ = std::make_unique<rt::CyclicThread>(
      rt::ThreadAttrs{.name = "ramp-plan",
                      .cpu = settings_.runtime.planner_cpu,
                      .fifo_priority = settings_.runtime.planner_priority},
      mode_, period_ns, *control_);
}

Stack::~Stack() { stop(); }

void Stack::start() {
  (void)rt::setup_process_memory(mode_);
  control_thread_->start();
  started_ = true;
}

void Stack::stop() {
  if (!started_) return;
  control_thread_->request_stop();
  control_thread_->join();
  started_ = false;
}

std::string Stack::status_line() const {
  const auto& s = control_->status();
  const auto& lat = control_thread_->stats().wakeup_latency_ns;
  char line[256];
  std::snprintf(line, sizeof(line),
                "%-34s cmd L %+5.2f R %+5.2f m/s | cycles %llu overruns %llu wake p99 %.0f us",
                drive_state_name(s.state.load()), s.left_mps.load(), s.right_mps.load(),
                static_cast<unsigned long long>(s.cycles.load()),
                static_cast<unsigned long long>(control_thread_->stats().overruns.load()),
                lat.percentile_ns(0.99) / 1e3);
  return line;
}

int Stack::run_until_shutdown(double duration_s, double status_period_s) {
  const std::int64_t start = rt::monotonic_now_ns();
  std::int64_t next_status = start + static_cast<std::int64_t>(status_period_s * 1e9);
  while (!rt::shutdown_requested()) {
    const std::int64_t now = rt::monotonic_now_ns();
    if (duration_s > 0 && now - start >= static_cast<std::int64_t>(duration_s * 1e9)) break;
    if (status_period_s > 0 && now >= next_status) {
      std::fprintf(stdout, "%s\n", status_line().c_str());
      std::fflush(stdout);
      next_status += static_cast<std::int64_t>(status_period_s * 1e9);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

std::string Stack::final_report() const {
  std::ostringstream out;
  const auto& st = control_thread_->stats();
  out << "control cycles " << st.cycles.load() << ", overruns " << st.overruns.load()
      << ", skipped periods " << st.skipped_periods.load() << "\n"
      << "wake-up latency p50 " << st.wakeup_latency_ns.percentile_ns(0.5) / 1e3 << " us, p99 "
      << st.wakeup_latency_ns.percentile_ns(0.99) / 1e3 << " us, max "
      << st.wakeup_latency_ns.max_ns() / 1e3 << " us\n"
      << "loop time p50 " << st.loop_time_ns.percentile_ns(0.5) / 1e3 << " us, max "
      << st.loop_time_ns.max_ns() / 1e3 << " us\n";
  return out.str();
}

}  // namespace ramp::app
