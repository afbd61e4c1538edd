// The flight recorder: every control cycle's FlightRecord appended to a
// memory-mapped ring file (rt::MappedRingWriter), so the last minutes of
// what the robot saw and did survive a crash or SIGKILL. Opened at start-up;
// a file that cannot be made (unwritable path, full disk) is counted and
// reported, and the robot runs without it. append() is real-time safe.
#pragma once

#include <string>

#include "app/config/runtime_params.hpp"
#include "app/runtime/flight_record.hpp"
#include "ramp/rt/counter.hpp"
#include "ramp/rt/mapped_ring.hpp"

namespace ramp::app {

struct FlightRecorderCounters {
  rt::Counter records;        // cycles appended
  rt::Counter open_failures;  // the file could not be made at start-up

  template <class V>
  void visit(V& v) const {
    v.counter("records", records, "cycles", "control cycles appended to the flight recorder");
    v.counter("open_failures", open_failures, "files",
              "flight recorder file not made (path unwritable, disk full): running without it");
  }
};

class FlightRecorder {
 public:
  // Never throws on a file problem: problem() says it. rate_hz sizes the ring.
  FlightRecorder(const FlightRecorderParams& params, double rate_hz);
  [[nodiscard]] bool active() const noexcept { return ring_.is_open(); }
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }
  [[nodiscard]] const FlightRecorderCounters& counters() const noexcept { return counters_; }

  // The control thread only.
  void append(const FlightRecord& r) noexcept {
    if (!ring_.is_open()) return;
    ring_.append(&r);
    ++counters_.records;
  }

 private:
  rt::MappedRingWriter ring_;
  std::string problem_;
  FlightRecorderCounters counters_;
};

}  // namespace ramp::app
