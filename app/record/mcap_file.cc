#include "app/record/mcap_file.hpp"

#include <algorithm>

namespace ramp::app::record {
namespace {

constexpr std::int64_t kRetryAfterNs = 5'000'000'000;  // after a failed open or write

}  // namespace

class McapFileSet::FileSink final : public ByteSink {
 public:
  explicit FileSink(const std::string& path) : f_(std::fopen(path.c_str(), "wb")) {}
  ~FileSink() override { (void)close(); }
  [[nodiscard]] bool is_open() const noexcept { return f_ != nullptr; }
  bool write(const std::uint8_t* data, std::size_t n) noexcept override {
    return f_ != nullptr && std::fwrite(data, 1, n, f_) == n;
  }
  // false: the last buffered bytes could not be written.
  bool close() noexcept {
    if (f_ == nullptr) return true;
    const bool ok = std::fclose(f_) == 0;
    f_ = nullptr;
    return ok;
  }

 private:
  std::FILE* f_;
};

McapFileSet::McapFileSet(FileSetOptions options, RecordCounters& counters)
    : options_(std::move(options)), counters_(counters) {
  open_next(0);
}

McapFileSet::~McapFileSet() { close(); }

std::string McapFileSet::file_name(const std::string& path, int index) {
  if (index == 0) return path;
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  const std::size_t at = has_ext ? dot : path.size();
  return path.substr(0, at) + "_" + std::to_string(index) + path.substr(at);
}

std::uint16_t McapFileSet::add_channel(const std::string& topic, const std::string& schema_name,
                                       const std::string& schema_data) {
  channels_.push_back({topic, schema_name, schema_data});
  if (writer_) declare(channels_.back());
  return static_cast<std::uint16_t>(channels_.size());
}

void McapFileSet::declare(const ChannelSpec& c) {
  auto s = std::find_if(schema_ids_.begin(), schema_ids_.end(),
                        [&](const auto& e) { return e.first == c.schema_name; });
  if (s == schema_ids_.end()) {
    schema_ids_.emplace_back(c.schema_name,
                             writer_->add_schema(c.schema_name, "ros2msg", c.schema_data));
    s = schema_ids_.end() - 1;
  }
  writer_->add_channel(s->second, c.topic, "cdr");
}

bool McapFileSet::open_next(std::int64_t now_ns) {
  const std::string name = file_name(options_.path, next_index_++);
  auto sink = std::make_unique<FileSink>(name);
  if (!sink->is_open()) {
    ++counters_.open_failures;
    retry_at_ns_ = now_ns + kRetryAfterNs;
    return false;
  }
  sink_ = std::move(sink);
  writer_ = std::make_unique<McapWriter>(*sink_, options_.writer);
  schema_ids_.clear();
  for (const ChannelSpec& c : channels_) declare(c);
  ++counters_.files;
  return true;
}

void McapFileSet::finish_file() {
  if (!writer_) return;
  const bool written = writer_->close();
  const bool closed = sink_->close();
  if (!written || !closed) ++counters_.write_failures;
  writer_.reset();
  sink_.reset();
}

void McapFileSet::write(std::uint16_t channel, std::uint64_t log_time_ns, const std::uint8_t* data,
                        std::size_t n, std::int64_t now_ns) {
  if (!writer_ && (now_ns < retry_at_ns_ || !open_next(now_ns))) {
    ++counters_.write_failures;
    return;
  }
  if (!writer_->add_message(channel, log_time_ns, log_time_ns, data, n)) {
    // A failed write leaves the file unreadable past it: counted, closed,
    // and a new file tried after the back-off.
    ++counters_.write_failures;
    finish_file();
    retry_at_ns_ = now_ns + kRetryAfterNs;
    return;
  }
  ++counters_.messages;
  counters_.bytes += n;
  // The next file is opened by the next message, so a run that ends right
  // after a rotation leaves no file without messages.
  if (options_.max_file_bytes > 0 && writer_->size_bytes() >= options_.max_file_bytes) {
    finish_file();
  }
}

void McapFileSet::close() { finish_file(); }

}  // namespace ramp::app::record
