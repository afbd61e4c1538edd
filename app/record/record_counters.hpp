// What the recorder counts (the telemetry thread is their only writer; the
// status and diagnostics show them).
#pragma once

#include "ramp/rt/counter.hpp"

namespace ramp::app::record {

struct RecordCounters {
  rt::Counter messages;        // written to a file (buffered in its chunk)
  rt::Counter bytes;           // message payload bytes of those
  rt::Counter files;           // opened
  rt::Counter open_failures;   // a file that could not be opened (unwritable path)
  rt::Counter write_failures;  // messages lost: no file open, a failed write (disk full)
  rt::Counter inputs_dropped;  // accepted inputs the input thread could not hand over

  template <class V>
  void visit(V& v) const {
    v.counter("record_messages", messages, "messages", "messages written to the recording");
    v.counter("record_bytes", bytes, "bytes", "message bytes written to the recording");
    v.counter("record_files", files, "files", "recording files opened (record.max_file_mb)");
    v.counter("record_open_failures", open_failures, "files",
              "recording files that could not be opened");
    v.counter("record_write_failures", write_failures, "messages",
              "messages not recorded: no file open or a failed write (disk full)");
    v.counter("record_inputs_dropped", inputs_dropped, "messages",
              "accepted inputs not recorded: the hand-over ring was full or the message too large");
  }
};

}  // namespace ramp::app::record
