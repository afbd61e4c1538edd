// What the telemetry thread reads, all of it safe from a non-real-time thread
// while the stack runs: the atomics and histograms the tasks keep, and the
// reader ends of the two telemetry mailboxes (this thread is their only
// reader).
#pragma once

#include <atomic>
#include <cstdint>

#include "app/record/record_counters.hpp"
#include "app/runtime/stack.hpp"
#include "ramp/rt/counter.hpp"

namespace ramp::app::dds {

// Counted by the telemetry thread itself.
struct TelemetryCounters {
  rt::Counter snapshots_taken;
  rt::Counter snapshots_dropped;  // control cycles never taken (overwritten)
  rt::Counter maps_written;
  rt::Counter writes;
  rt::Counter write_failures;  // dds_write returned an error
  rt::Counter inputs_invalid;  // written by the DDS input thread (DdsInputs), live
  rt::Counter scans_written;
  rt::Counter scans_dropped;  // overwritten before telemetry took them
  rt::Counter rollouts_written;
  rt::Counter rollouts_dropped;
  record::RecordCounters record;  // the MCAP recording (record.path)

  template <class V>
  void visit(V& v) const {
    v.counter("snapshots_taken", snapshots_taken, "cycles", "control snapshots taken by telemetry");
    v.counter("snapshots_dropped", snapshots_dropped, "cycles",
              "control snapshots overwritten before telemetry took them");
    v.counter("maps_written", maps_written, "maps", "OccupancyGrid samples written");
    v.counter("writes", writes, "samples", "dds_write calls");
    v.counter("write_failures", write_failures, "samples", "dds_write errors");
    v.counter("inputs_invalid", inputs_invalid, "samples",
              "input samples without data, take errors");
    v.counter("scans_written", scans_written, "scans", "scan PointCloud2 samples written");
    v.counter("scans_dropped", scans_dropped, "scans",
              "scans overwritten before telemetry took them");
    v.counter("rollouts_written", rollouts_written, "samples",
              "rollout PointCloud2 samples written");
    v.counter("rollouts_dropped", rollouts_dropped, "samples",
              "rollout sets overwritten before telemetry took them");
    record.visit(v);
  }
};

}  // namespace ramp::app::dds
