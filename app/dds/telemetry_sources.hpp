// What the telemetry thread reads, all of it safe from a non-real-time thread
// while the stack runs: the atomics and histograms the tasks keep, and the
// reader ends of the two telemetry mailboxes (this thread is their only
// reader).
#pragma once

#include <atomic>
#include <cstdint>

#include "app/runtime/stack.hpp"

namespace ramp::app::dds {

// Counted by the telemetry thread itself.
struct TelemetryCounters {
  std::atomic<std::uint64_t> snapshots_taken{0};
  std::atomic<std::uint64_t> snapshots_dropped{0};  // control cycles never taken (overwritten)
  std::atomic<std::uint64_t> maps_written{0};
  std::atomic<std::uint64_t> writes{0};
  std::atomic<std::uint64_t> write_failures{0};  // dds_write returned an error
  std::atomic<std::uint64_t> inputs_invalid{0};  // from DdsInputs

  template <class V>
  void visit(V& v) const {
    v.counter("dds", "snapshots_taken", snapshots_taken.load(), "cycles",
              "control snapshots taken by telemetry");
    v.counter("dds", "snapshots_dropped", snapshots_dropped.load(), "cycles",
              "control snapshots overwritten before telemetry took them");
    v.counter("dds", "maps_written", maps_written.load(), "maps", "OccupancyGrid samples written");
    v.counter("dds", "writes", writes.load(), "samples", "dds_write calls");
    v.counter("dds", "write_failures", write_failures.load(), "samples", "dds_write errors");
    v.counter("dds", "inputs_invalid", inputs_invalid.load(), "samples",
              "input samples without data, take errors");
  }
};

}  // namespace ramp::app::dds
