// A recording as a set of MCAP files on disk: FILE.mcap, then FILE_1.mcap,
// FILE_2.mcap, ... each begun when the previous one has passed
// max_file_bytes, each complete in itself (every schema and channel, its own
// summary). A file that cannot be opened or written is counted, closed as it
// is, and the next one tried after a back-off: recording never stops the
// robot.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/record/mcap_writer.hpp"
#include "app/record/record_counters.hpp"

namespace ramp::app::record {

struct FileSetOptions {
  std::string path;                  // FILE.mcap
  std::uint64_t max_file_bytes = 0;  // 0: one file
  WriterOptions writer;
};

class McapFileSet {
 public:
  McapFileSet(FileSetOptions options, RecordCounters& counters);
  ~McapFileSet();
  McapFileSet(const McapFileSet&) = delete;
  McapFileSet& operator=(const McapFileSet&) = delete;

  // A channel of every file (ids from 1, the same in each file). Schemas
  // with the same name are written once per file.
  std::uint16_t add_channel(const std::string& topic, const std::string& schema_name,
                            const std::string& schema_data);
  // now_ns: the monotonic clock, for the back-off after a failure.
  void write(std::uint16_t channel, std::uint64_t log_time_ns, const std::uint8_t* data,
             std::size_t n, std::int64_t now_ns);
  // Completes the open file (summary, footer).
  void close();

  // The name of file `index` of the set (0: the path itself).
  [[nodiscard]] static std::string file_name(const std::string& path, int index);

 private:
  struct ChannelSpec {
    std::string topic, schema_name, schema_data;
  };
  class FileSink;
  bool open_next(std::int64_t now_ns);
  void declare(const ChannelSpec& c);
  void finish_file();

  FileSetOptions options_;
  RecordCounters& counters_;
  std::vector<ChannelSpec> channels_;
  std::vector<std::pair<std::string, std::uint16_t>> schema_ids_;  // of the open file
  std::unique_ptr<FileSink> sink_;
  std::unique_ptr<McapWriter> writer_;
  int next_index_ = 0;
  std::int64_t retry_at_ns_ = 0;
};

}  // namespace ramp::app::record
