// A fake pair of CiA 402 drives in their own process, on the seqpacket CAN
// transport (this kernel has no AF_CAN), for the crash test and the e2e bench.
//
//   fake_drives CONFIG [--moving-file F] [--command-timeout-s S] [--run-s S]
//               [--fault-after-s S] [--trace-file F]
//
// Listens at can.socket_path, accepts ramp, steps the drives every 2 ms.
// Writes --moving-file once a drive runs a non-zero velocity. Without --run-s
// it waits for ramp's master heartbeat to stop and the drives to stand
// still, then prints
//   standstill: <s> s after the last master heartbeat (consumer timeout <s> s, ...)
// and exits 0 (1 if that does not happen within 60 s). --command-timeout-s
// sets the drives' own command watchdog (the crash test sets it long, so only
// the heartbeat can stop them in time). With --run-s it just runs that long;
// --fault-after-s faults the left drive (error 0x2310, an emergency) that
// long after the drives first moved. --trace-file writes one line per change
// of the left drive's target velocity ("<s> velocity <counts>") and one when
// it leaves Operation Enabled ("<s> state <name>"): the shutdown test reads
// the ramp-down and the Shutdown after it from there.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "app/config/settings.hpp"
#include "ramp/hal/can/fake_motor_controller.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace {

double now_s() { return static_cast<double>(ramp::rt::monotonic_now_ns()) * 1e-9; }

}  // namespace

int main(int argc, char** argv) {
  using namespace ramp;
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: fake_drives CONFIG [--moving-file F] [--command-timeout-s S] "
                 "[--run-s S]\n");
    return 2;
  }
  std::string moving_file;
  double run_s = 0.0;
  double fault_after_s = -1.0;
  std::FILE* trace = nullptr;
  app::Settings s = app::load_settings_file(argv[1]);
  for (int i = 2; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--moving-file") == 0) moving_file = argv[i + 1];
    if (std::strcmp(argv[i], "--command-timeout-s") == 0) {
      s.can.command_timeout_s = std::atof(argv[i + 1]);
    }
    if (std::strcmp(argv[i], "--run-s") == 0) run_s = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--fault-after-s") == 0) fault_after_s = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--trace-file") == 0)
      trace = std::fopen(argv[i + 1], "a");  // appended to by the test too
  }
  auto transport = hal::accept_seqpacket(s.can.socket_path, 60.0);
  if (!transport) {
    std::fprintf(stderr, "fake_drives: nobody connected to %s\n", s.can.socket_path.c_str());
    return 1;
  }
  hal::FakeCia402Drives drives(s.can, std::move(transport));
  const double t0 = now_s();
  bool moving = false;
  double moving_since_s = 0.0;
  std::int32_t traced_velocity = 0;
  hal::cia402::DriveState traced_state = hal::cia402::DriveState::kUnknown;
  while (now_s() - t0 < (run_s > 0.0 ? run_s : 60.0)) {
    const double t = now_s();
    drives.step(t);
    const auto& l = drives.drive(0);
    const auto& r = drives.drive(1);
    if (trace != nullptr && l.target_velocity != traced_velocity) {
      traced_velocity = l.target_velocity;
      std::fprintf(trace, "%.4f velocity %d\n", t - t0, static_cast<int>(traced_velocity));
      std::fflush(trace);
    }
    if (trace != nullptr && l.state != traced_state) {
      traced_state = l.state;
      std::fprintf(trace, "%.4f state %s\n", t - t0, hal::cia402::to_string(traced_state));
      std::fflush(trace);
    }
    if (!moving && (l.target_velocity != 0 || r.target_velocity != 0)) {
      moving = true;
      moving_since_s = t;
      if (!moving_file.empty()) {
        if (std::FILE* f = std::fopen(moving_file.c_str(), "w")) std::fclose(f);
      }
    }
    if (fault_after_s >= 0.0 && moving && t - moving_since_s >= fault_after_s) {
      drives.inject_fault(0, 0x2310);
      fault_after_s = -1.0;  // once
    }
    if (run_s <= 0.0 && moving && l.master_lost && r.master_lost && l.target_velocity == 0 &&
        r.target_velocity == 0) {
      const double last_beat = std::max(l.last_master_beat_s, r.last_master_beat_s);
      std::printf(
          "standstill: %.3f s after the last master heartbeat (consumer timeout %.3f s, "
          "reaction %llu+%llu, command watchdog stops %llu)\n",
          t - last_beat, s.can.consumer_heartbeat_timeout_s,
          static_cast<unsigned long long>(l.master_loss_reactions),
          static_cast<unsigned long long>(r.master_loss_reactions),
          static_cast<unsigned long long>(drives.watchdog_stops()));
      return 0;
    }
    rt::sleep_until_ns(rt::monotonic_now_ns() + 2'000'000);
  }
  if (run_s > 0.0) return 0;
  std::printf("FAIL: %s\n", moving ? "the drives never stopped after the heartbeat stopped"
                                   : "the drives never moved");
  return 1;
}
