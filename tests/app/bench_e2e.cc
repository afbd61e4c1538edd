// End-to-end figures of the onboard stack (scripts/bench e2e): a real capture
// replayed in a loop at its recorded rate through the whole Stack (LiDAR
// thread, mapper, control cycle with the planner), wheel commands over the
// seqpacket CAN transport to fake CiA 402 drives in another process
// (tests/app/fake_drives, started by the script). Prints LiDAR packet ->
// CAN write latency, wake-up lateness, loop time, overruns, RSS.
//
//   bench_e2e CONFIG PCAP MODEL DURATION_S SOCKET_PATH
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "app/runtime/stack.hpp"
#include "bench_support.hpp"
#include "ramp/rt/shutdown_signal.hpp"

namespace {

double rss_mib() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1 << 20);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ramp;
  using bench::print_hist;
  if (argc != 6) {
    std::fprintf(stderr, "usage: bench_e2e CONFIG PCAP MODEL DURATION_S SOCKET_PATH\n");
    return 2;
  }
  app::Settings s = bench::replay_settings(argv[1], argv[2], argv[3], "");
  const app::Settings o = app::load_settings_text(
      std::string("can:\n  transport: seqpacket\n  socket_path: \"") + argv[5] + "\"\n",
      "bench_e2e");
  s.can.transport = o.can.transport;
  s.can.socket_path = o.can.socket_path;
  s.watchdog.on_bench = true;  // a parked robot driving its wheels: the bench
  s.dds.enabled = false;
  const double duration_s = std::atof(argv[4]);
  rt::install_shutdown_handlers();
  app::StackOptions opt;
  opt.static_pose = app::PlanarPose{};
  opt.goal = app::Goal{20.0, 0.0};
  opt.stop_at_end_of_recording = false;
  opt.loop_recording = true;
  app::Stack stack(s, opt);
  const double rss0 = rss_mib();
  stack.start();
  const double rss_start = rss_mib();
  // RSS once a minute: a leak grows with the run, a warm-up (pages of the
  // preallocated buffers first touched, DDS and TBB start-up) does not.
  std::vector<double> rss_by_minute;
  int rc = 0;
  for (double done_s = 0.0; done_s < duration_s && rc == 0 && !rt::shutdown_requested();) {
    const double chunk_s = std::min(60.0, duration_s - done_s);
    rc = stack.run_until_shutdown(chunk_s, 0.0);
    done_s += chunk_s;
    rss_by_minute.push_back(rss_mib());
  }
  const double rss_end = rss_mib();
  stack.stop();
  const auto& c = stack.control_status();
  const auto& cs = stack.control_cycle_stats();
  std::printf("bench_e2e: %s (%s), %.0f s, config %s, rt_mode %s\n", argv[2], argv[3], duration_s,
              argv[1],
              std::string(core::choice_name(app::kRtModeNames, s.runtime.rt_mode)).c_str());
  print_hist("e2e packet -> CAN write", c.e2e_ns);
  // The shape of the end-to-end distribution: slices the cycle's phase
  // follows and the others of the same turn (docs/results/benchmarks.md).
  std::printf("e2e percentiles [ms]:");
  for (const double q : {0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 0.99}) {
    std::printf(" p%g %.2f", q * 100, static_cast<double>(c.e2e_ns.percentile_ns(q)) / 1e6);
  }
  std::printf("\n");
  print_hist("e2e newest slice -> CAN write", c.e2e_newest_ns);
  print_hist("control wake-up lateness", cs.wakeup_latency_ns);
  print_hist("control loop time", cs.loop_time_ns);
  print_hist("plan", c.plan.ns);
  print_hist("map update", stack.mapper_counters().update.ns);
  print_hist("CAN read + write", c.can_write.ns);
  std::printf(
      "cycles %llu overruns %llu skipped %llu; slices timed %llu unmatched %llu; "
      "recording passes %llu; slices dropped %llu\n",
      static_cast<unsigned long long>(cs.cycles.load()),
      static_cast<unsigned long long>(cs.overruns.load()),
      static_cast<unsigned long long>(cs.skipped_periods.load()),
      static_cast<unsigned long long>(c.e2e_slices.load()),
      static_cast<unsigned long long>(c.e2e_unmatched.load()),
      static_cast<unsigned long long>(stack.lidar_counters().loops.load()),
      static_cast<unsigned long long>(stack.lidar_counters().slices_dropped.load()));
  std::printf(
      "overruns by cause: late wake-up %llu, long loop %llu (last: woke %llu us late, "
      "loop %llu us)\n",
      static_cast<unsigned long long>(cs.overruns_late_wakeup.load()),
      static_cast<unsigned long long>(cs.overruns_long_loop.load()),
      static_cast<unsigned long long>(cs.last_overrun_wakeup_us.load()),
      static_cast<unsigned long long>(cs.last_overrun_loop_us.load()));
  std::printf("RSS before start %.1f MiB, after start %.1f MiB, at end %.1f MiB\n", rss0, rss_start,
              rss_end);
  std::printf("RSS each minute [MiB]:");
  for (const double r : rss_by_minute) std::printf(" %.1f", r);
  if (rss_by_minute.size() >= 2) {
    const double half = rss_by_minute[(rss_by_minute.size() - 1) / 2];
    std::printf("; second half of the run: %+.1f MiB", rss_end - half);
  }
  std::printf("\n");
  std::printf("%s", stack.final_report().c_str());
  return rc;
}
