// The cost of recording (scripts/bench record): the whole stack with DDS on
// loopback replays a real capture in a loop at its recorded rate, in phases
// without and with `record.path`, alternating in one process (off, on, off,
// on) so that both see the same machine. Per phase: the control cycle's loop
// time and wake-up lateness, the planner's time, overruns, the process's CPU
// time, and with recording its size per minute of replay.
//
//   bench_record CONFIG PCAP MODEL CALIBRATION DURATION_S OUT_DIR
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "app/dds/dds_node.hpp"
#include "app/runtime/stack.hpp"
#include "bench_support.hpp"
#include "ramp/rt/shutdown_signal.hpp"

namespace {

using namespace ramp;

double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const auto s = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return s(u.ru_utime) + s(u.ru_stime);
}

std::uint64_t recording_bytes(const std::string& path) {
  std::uint64_t n = 0;
  for (int i = 0;; ++i) {
    const std::string f = app::record::McapFileSet::file_name(path, i);
    if (!std::filesystem::exists(f)) return n;
    n += std::filesystem::file_size(f);
  }
}

void phase(const app::Settings& s, double duration_s, int index) {
  app::StackOptions opt;
  opt.static_pose = app::PlanarPose{};
  opt.goal = app::Goal{20.0, 0.0};
  opt.stop_at_end_of_recording = false;
  opt.loop_recording = true;
  opt.use_can = false;
  opt.telemetry = true;
  app::Stack stack(s, opt);
  app::dds::DdsNode node(stack);
  node.start();
  stack.start();
  const double cpu0 = cpu_s();
  (void)stack.run_until_shutdown(duration_s, 0.0);
  const double cpu = cpu_s() - cpu0;
  stack.stop();
  node.stop();
  const bool on = !s.record.path.empty();
  const auto& cs = stack.control_cycle_stats();
  std::printf("--- phase %d: recording %s, %.0f s\n", index, on ? "ON" : "off", duration_s);
  bench::print_hist("control loop time", cs.loop_time_ns);
  bench::print_hist("control wake-up lateness", cs.wakeup_latency_ns);
  bench::print_hist("plan", stack.control_status().plan.ns);
  std::printf("cycles %llu overruns %llu; process CPU %.3f s per s\n",
              static_cast<unsigned long long>(cs.cycles.load()),
              static_cast<unsigned long long>(cs.overruns.load()), cpu / duration_s);
  if (on) {
    const auto& r = node.record_counters();
    const double mb = static_cast<double>(recording_bytes(s.record.path)) * 1e-6;
    std::printf(
        "recording: %llu messages, %.1f MB of messages, %.2f MB on disk = %.1f MB per minute; "
        "%llu not recorded\n",
        static_cast<unsigned long long>(r.messages.load()), r.bytes * 1e-6, mb,
        mb * 60.0 / duration_s,
        static_cast<unsigned long long>(r.write_failures + r.inputs_dropped));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: bench_record CONFIG PCAP MODEL CALIBRATION DURATION_S OUT_DIR\n");
    return 2;
  }
  app::Settings s = bench::replay_settings(argv[1], argv[2], argv[3], argv[4]);
  s.dds.enabled = true;
  const double phase_s = std::atof(argv[5]) / 4.0;
  rt::install_shutdown_handlers();
  std::printf("bench_record: %s (%s), config %s, 4 phases of %.0f s\n", argv[2], argv[3], argv[1],
              phase_s);
  for (int i = 0; i < 4 && !rt::shutdown_requested(); ++i) {
    s.record.path = i % 2 == 0 ? "" : std::string(argv[6]) + "/phase" + std::to_string(i) + ".mcap";
    phase(s, phase_s, i);
  }
  return 0;
}
