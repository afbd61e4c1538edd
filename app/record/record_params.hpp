// record.*: the MCAP recording the telemetry thread writes (app/record).
#pragma once

#include <string>
#include <vector>

namespace ramp::app {

struct RecordParams {
  std::string path;          // "": no recording (`--record FILE` sets it)
  double max_file_mb = 0.0;  // 0: one file
  int chunk_kb = 1024;
  int zstd_level = 3;

  template <class V>
  void visit(V& v) {
    v.text("path", path,
           "MCAP file of every output topic and the accepted inputs, ROS 2 definitions "
           "(ros2msg, cdr); needs dds.enabled (\"\": no recording)");
    v.value("max_file_mb", max_file_mb, 0.0, 1.0e6, "MB",
            "begin FILE_1.mcap, FILE_2.mcap, ... once a file passes this size (0: one file)");
    v.value("chunk_kb", chunk_kb, 16, 65536, "KiB",
            "uncompressed messages per zstd chunk (what a reader decompresses at once)");
    v.value("zstd_level", zstd_level, 1, 19, "", "zstd compression level of the chunks");
  }
};

// Problems of a recording that cannot run: the telemetry thread records, so
// a path needs dds.enabled. "key: found 'X', allowed ..." lines.
inline void check_record(const RecordParams& r, bool dds_enabled, const std::string& key,
                         std::vector<std::string>& problems) {
  if (!r.path.empty() && !dds_enabled) {
    problems.push_back(key + ": found '" + r.path +
                       "', allowed: \"\" while dds.enabled is false (the telemetry thread "
                       "records)");
  }
}

}  // namespace ramp::app
