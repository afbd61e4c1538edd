// `ramp recorder FILE`: what the flight recorder kept (app/runtime/
// flight_recorder.hpp), decoded by the schema the file carries. Prints a
// summary and the newest cycle; --csv exports the cycles, --last S keeps the
// newest S seconds, --plot draws them (app/cli/recorder_plot.py, matplotlib).
#include <sys/wait.h>
#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "app/cli/arg_parse.hpp"
#include "app/cli/commands.hpp"
#include "ramp/rt/mapped_ring.hpp"
#include "ramp/rt/record_schema.hpp"

namespace ramp::app {
namespace {

struct Decoded {
  rt::RingContents ring;
  std::vector<rt::RecordField> fields;
  const rt::RecordField* wake = nullptr;  // the wake_ns field every record has
};

Decoded decode(const std::string& path) {
  Decoded d{.ring = rt::read_ring_file(path)};
  d.fields = rt::parse_record_schema(d.ring.schema, d.ring.header.record_bytes);
  for (const auto& f : d.fields) {
    if (f.name == "wake_ns" && f.type == "i64") d.wake = &f;
  }
  if (d.wake == nullptr) throw std::runtime_error(path + ": the records have no wake_ns field");
  return d;
}

std::int64_t wake_ns(const Decoded& d, const std::vector<unsigned char>& r) {
  std::int64_t v = 0;
  std::memcpy(&v, r.data() + d.wake->offset, sizeof v);
  return v;
}

double wall_s(const Decoded& d, const std::vector<unsigned char>& r) {
  return static_cast<double>(wake_ns(d, r) + d.ring.header.wall_minus_mono_ns) * 1e-9;
}

// The newest `last_s` seconds of records (all when last_s <= 0).
std::size_t first_kept(const Decoded& d, double last_s) {
  const auto& rs = d.ring.records;
  if (last_s <= 0.0 || rs.empty()) return 0;
  const std::int64_t from = wake_ns(d, rs.back()) - static_cast<std::int64_t>(last_s * 1e9);
  std::size_t i = rs.size();
  while (i > 0 && wake_ns(d, rs[i - 1]) >= from) --i;
  return i;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void write_csv(const Decoded& d, std::size_t first, std::ostream& out) {
  out << "wall_time_s";
  for (const auto& f : d.fields) out << ',' << f.name;
  out << '\n';
  char t[32];
  for (std::size_t i = first; i < d.ring.records.size(); ++i) {
    const auto& r = d.ring.records[i];
    std::snprintf(t, sizeof t, "%.6f", wall_s(d, r));
    out << t;
    for (const auto& f : d.fields) out << ',' << csv_cell(rt::record_text(f, r.data()));
    out << '\n';
  }
}

void print_summary(const std::string& path, const Decoded& d, std::size_t first) {
  const auto& h = d.ring.header;
  const auto& rs = d.ring.records;
  std::printf("%s: %zu cycles kept of %" PRIu64 " recorded (ring of %" PRIu64 " slots, %" PRIu64
              " torn)\n",
              path.c_str(), rs.size(), h.appended, h.capacity, d.ring.torn);
  if (rs.empty()) return;
  const double t0 = wall_s(d, rs[first]), t1 = wall_s(d, rs.back());
  std::printf("span: %.3f s, %.6f to %.6f (wall clock, s since the epoch)\n", t1 - t0, t0, t1);
  std::printf("newest cycle:\n");
  for (const auto& f : d.fields) {
    std::printf("  %-18s %s%s%s\n", f.name.c_str(), rt::record_text(f, rs.back().data()).c_str(),
                f.unit.empty() ? "" : " ", f.unit.c_str());
  }
}

// The plot script beside an installed binary, else in the source tree.
std::string plot_script() {
  if (const char* env = std::getenv("RAMP_RECORDER_PLOT")) return env;
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    std::string dir(exe, static_cast<std::size_t>(n));
    dir = dir.substr(0, dir.rfind('/'));
    const std::string installed = dir + "/../share/ramp/recorder_plot.py";
    if (access(installed.c_str(), R_OK) == 0) return installed;
  }
  return RAMP_RECORDER_PLOT_SCRIPT;
}

int plot(const Decoded& d, std::size_t first, const std::string& png) {
  char tmp[] = "/tmp/ramp-recorder-XXXXXX";
  const int fd = mkstemp(tmp);
  if (fd < 0) return 1;
  close(fd);
  {
    std::ofstream out(tmp);
    write_csv(d, first, out);
  }
  const std::string script = plot_script();
  const pid_t pid = fork();
  if (pid == 0) {
    // Debian's interpreter, where python3-matplotlib installs (a pyenv shim
    // first on PATH would not see it).
    execl("/usr/bin/python3", "python3", script.c_str(), tmp, png.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  unlink(tmp);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "ramp recorder: plotting with %s failed (python3 with matplotlib)\n",
                 script.c_str());
    return 1;
  }
  std::printf("wrote %s\n", png.c_str());
  return 0;
}

}  // namespace

int cmd_recorder(int argc, char** argv) {
  std::string path, csv, png;
  double last_s = 0.0;
  CLI::App app(
      "Read a flight recorder file (flight_recorder.path): a summary and the newest "
      "control cycle, or the cycles as CSV or a plot. Exit 0: read; 1: not a "
      "recorder file or unreadable.",
      "ramp recorder");
  setup_command(app);
  app.add_option("FILE", path, "the recorder file")->required();
  app.add_option("--csv", csv, "write the cycles as CSV to this file ('-': stdout)");
  add_number(app, "--last", last_s, kPositive, "only the newest S seconds")->type_name("S");
  app.add_option("--plot", png, "draw speeds, commands, input ages and stage times to this PNG");
  if (const auto rc = parse_command_line(app, argc, argv)) return *rc;
  try {
    const Decoded d = decode(path);
    const std::size_t first = first_kept(d, last_s);
    if (csv == "-") {
      write_csv(d, first, std::cout);
    } else if (!csv.empty()) {
      std::ofstream out(csv);
      if (!out) throw std::runtime_error(csv + ": cannot write");
      write_csv(d, first, out);
    }
    if (csv != "-") print_summary(path, d, first);
    if (!png.empty()) return plot(d, first, png);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ramp recorder: %s\n", e.what());
    return 1;
  }
}

}  // namespace ramp::app
