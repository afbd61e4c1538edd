// What the CAN side counts. Written only by the control thread (the one that
// calls the wheel driver), readable from any thread (rt::Counter); walk them
// with rt::for_each_counter / rt::format_counters (rt/counter_schema.hpp).
#pragma once

#include "ramp/rt/counter.hpp"

namespace ramp::hal {

struct CanTransportCounters {
  rt::Counter sent, received;
  rt::Counter tx_dropped;       // ENOBUFS / EAGAIN: the queue was full, frame not sent
  rt::Counter tx_errors;        // other send errors
  rt::Counter rx_errors;        // receive errors / malformed records
  rt::Counter error_frames;     // CAN error frames (SocketCAN, or injected by a fake)
  rt::Counter bus_off;          // error frames reporting bus-off
  rt::Counter reopen_failures;  // reconnect attempts that failed
  rt::Counter reopens;          // reconnects that succeeded

  template <class V>
  void visit(V& v) const {
    v.counter("sent", sent, "frames", "frames handed to the bus");
    v.counter("received", received, "frames", "data frames received");
    v.counter("tx_dropped", tx_dropped, "frames", "send queue full, frame dropped");
    v.counter("tx_errors", tx_errors, "frames", "other send errors");
    v.counter("rx_errors", rx_errors, "records", "receive errors or malformed records");
    v.counter("error_frames", error_frames, "frames", "CAN error frames");
    v.counter("bus_off", bus_off, "events", "bus-off reported by the controller");
    v.counter("reopen_failures", reopen_failures, "attempts", "reconnects that failed");
    v.counter("reopens", reopens, "attempts", "reconnects that succeeded");
  }
};

struct WheelCounters {
  rt::Counter cycles;
  rt::Counter commands_sent;  // velocity frames sent (per wheel)
  rt::Counter clamped;        // out-of-limit commands clamped
  rt::Counter non_finite;     // NaN / inf commands replaced by 0
  rt::Counter send_failures;  // transport refused a frame
  rt::Counter drive_faults;   // CiA 402 fault state seen (episodes)
  rt::Counter heartbeat_timeouts;
  rt::Counter sdo_timeouts;
  rt::Counter sdo_aborts;
  rt::Counter unexpected_frames;        // frames nobody expected (ignored)
  rt::Counter bus_errors;               // error frames / bus-off seen by the transport
  rt::Counter malformed_frames;         // our drives' COB-IDs but too short / remote request
  rt::Counter emergencies;              // EMCY frames (0x80+node) with a non-zero error code
  rt::Counter quick_stops;              // a drive reported quick stop active (episodes)
  rt::Counter fault_resets;             // fault resets sent (controlword 0x80)
  rt::Counter fault_resets_refused;     // faults the policy left standing
  rt::Counter master_heartbeats;        // heartbeats ramp produced as NMT master
  rt::Counter link_losses;              // link declared dead (closed, sends failing, all silent)
  rt::Counter link_retries;             // bring-up retried after a back-off
  rt::Counter feedback_stale;           // read() cycles without fresh measured velocity (active)
  rt::Counter commissioning_failures;   // drives not enabled: an object refused or read back wrong
  rt::Counter commissioning_tolerated;  // such answers on objects named in can.optional_objects
  rt::Counter foreign_master_heartbeats;  // heartbeats on ramp's own COB-ID from someone else

  template <class V>
  void visit(V& v) const {
    v.counter("cycles", cycles, "cycles", "driver cycles");
    v.counter("commands_sent", commands_sent, "frames", "velocity commands sent");
    v.counter("clamped", clamped, "commands", "out-of-limit commands clamped");
    v.counter("non_finite", non_finite, "commands", "NaN / inf commands replaced by 0");
    v.counter("send_failures", send_failures, "frames", "frames the transport refused");
    v.counter("drive_faults", drive_faults, "episodes", "drive fault state seen");
    v.counter("heartbeat_timeouts", heartbeat_timeouts, "episodes", "drive heartbeat missing");
    v.counter("sdo_timeouts", sdo_timeouts, "requests", "SDO answers missing");
    v.counter("sdo_aborts", sdo_aborts, "requests", "SDO requests aborted by a drive");
    v.counter("unexpected_frames", unexpected_frames, "frames", "frames nobody expected");
    v.counter("bus_errors", bus_errors, "frames", "CAN error frames seen");
    v.counter("malformed_frames", malformed_frames, "frames", "drive frames too short or RTR");
    v.counter("emergencies", emergencies, "frames", "EMCY frames with an error code");
    v.counter("quick_stops", quick_stops, "episodes", "drive in quick stop");
    v.counter("fault_resets", fault_resets, "resets", "fault resets sent");
    v.counter("fault_resets_refused", fault_resets_refused, "faults",
              "faults the reset policy left standing");
    v.counter("master_heartbeats", master_heartbeats, "frames", "NMT master heartbeats sent");
    v.counter("link_losses", link_losses, "episodes", "CAN link declared dead");
    v.counter("link_retries", link_retries, "attempts", "link bring-up retried after back-off");
    v.counter("feedback_stale", feedback_stale, "cycles", "active cycles without fresh velocity");
    v.counter("foreign_master_heartbeats", foreign_master_heartbeats, "frames",
              "heartbeats on ramp's own master COB-ID from another node");
    v.counter("commissioning_failures", commissioning_failures, "bring-ups",
              "drive not enabled: a commissioned object refused or read back different");
    v.counter("commissioning_tolerated", commissioning_tolerated, "objects",
              "refused or different objects named in can.optional_objects");
  }
};

}  // namespace ramp::hal
