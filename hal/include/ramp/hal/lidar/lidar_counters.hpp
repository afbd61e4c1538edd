// Counters of everything that goes wrong between the wire and a scan.
// Written by the one thread that decodes (rt::Counter: single writer);
// readable from any thread, walkable through visit() (rt/counter_schema.hpp);
// copying the struct takes a snapshot. Never reset behind the decoder's back.
#pragma once

#include <cstdint>

#include "ramp/rt/counter.hpp"

namespace ramp::hal {

// A gap in a sensor's own clock longer than a whole turn at 10 Hz is a
// silence (dropout, cable, switch), not lost packets: both decoders end the
// open scan there and count it in `silences`.
inline constexpr std::uint64_t kSensorSilenceUs = 100'000;

struct LidarCounters {
  rt::Counter packets;              // data packets offered to the decoder
  rt::Counter decoded;              // accepted and turned into points
  rt::Counter wrong_size;           // payload length not the model's
  rt::Counter wrong_source;         // not in the allowlist (receiver / pcap filter)
  rt::Counter bad_block_flag;       // Velodyne block without FF EE: whole packet dropped
  rt::Counter product_mismatch;     // product byte / profile not the configured model
  rt::Counter azimuth_gaps;         // missing packets seen as an azimuth / measurement_id jump
  rt::Counter out_of_order;         // azimuth / measurement_id went backwards inside a scan
  rt::Counter silences;             // sensor clock jumped forward > 100 ms; the open scan ended
  rt::Counter late_packets;         // packets of a frame already handed out
  rt::Counter bad_column;           // Ouster column with invalid status / id out of range
  rt::Counter points_dropped_full;  // scan buffer full (should stay 0)
  rt::Counter scans;                // scans handed out
  rt::Counter points;               // points produced
  rt::Counter position_packets;     // Velodyne 8308 / Ouster IMU packets seen
  rt::Counter position_bad;         // position packets of a wrong size

  template <class V>
  void visit(V& v) const {
    v.counter("packets", packets, "packets", "data packets offered to the decoder");
    v.counter("decoded", decoded, "packets", "accepted and turned into points");
    v.counter("wrong_size", wrong_size, "packets", "payload length not the model's");
    v.counter("wrong_source", wrong_source, "packets", "source not in the allowlist");
    v.counter("bad_block_flag", bad_block_flag, "packets", "Velodyne block without FF EE");
    v.counter("product_mismatch", product_mismatch, "packets", "not the configured model");
    v.counter("azimuth_gaps", azimuth_gaps, "gaps", "missing packets inside a scan");
    v.counter("out_of_order", out_of_order, "packets", "went backwards inside a scan");
    v.counter("silences", silences, "gaps", "sensor silent > 100 ms: the open scan ended there");
    v.counter("late_packets", late_packets, "packets", "packets of a scan already handed out");
    v.counter("bad_column", bad_column, "columns", "Ouster column invalid or out of range");
    v.counter("points_dropped_full", points_dropped_full, "points", "scan buffer full");
    v.counter("scans", scans, "scans", "scans handed out");
    v.counter("points", points, "points", "points produced");
    v.counter("position_packets", position_packets, "packets", "position / IMU packets seen");
    v.counter("position_bad", position_bad, "packets", "position packets of a wrong size");
  }
};

}  // namespace ramp::hal
