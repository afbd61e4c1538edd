#include "app/dds/top_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ramp::app::dds {
namespace {

const char* health_name(std::uint8_t h) {
  switch (h) {
    case 0:
      return "OK";
    case 1:
      return "DEGRADED";
    case 2:
      return "STOPPING";
    case 3:
      return "STOPPED";
  }
  return "?";
}

std::string fmt(const char* f, auto... args) {
  char b[256];
  std::snprintf(b, sizeof(b), f, args...);
  return b;
}

void draw_map(const TopFrame& f, std::vector<std::string>& out) {
  const auto& m = *f.map;
  const auto& s = *f.status;
  if (m.info.width == 0 || m.info.resolution <= 0.0f) return;
  const double res = m.info.resolution;
  const double ox = m.info.origin.position.x, oy = m.info.origin.position.y;
  // Cells per character: the whole map in the picture; a character shows the
  // worst cell under it (occupied beats free beats unknown).
  const double span_x = m.info.width * res, span_y = m.info.height * res;
  const double cx = span_x / f.map_cols, cy = span_y / f.map_rows;
  std::vector<std::string> pic(f.map_rows, std::string(f.map_cols, ' '));
  for (std::uint32_t r = 0; r < m.info.height; ++r) {
    for (std::uint32_t c = 0; c < m.info.width; ++c) {
      const std::int8_t v = m.data._buffer[r * m.info.width + c];
      if (v < 0) continue;
      const int pc = std::min(f.map_cols - 1, static_cast<int>((c + 0.5) * res / cx));
      const int pr =
          f.map_rows - 1 - std::min(f.map_rows - 1, static_cast<int>((r + 0.5) * res / cy));
      char& ch = pic[pr][pc];
      if (v >= 50) {
        ch = '#';
      } else if (ch == ' ') {
        ch = '.';
      }
    }
  }
  const auto put = [&](double x, double y, char ch) {
    const int pc = static_cast<int>((x - ox) / cx),
              pr = f.map_rows - 1 - static_cast<int>((y - oy) / cy);
    if (pc >= 0 && pc < f.map_cols && pr >= 0 && pr < f.map_rows) pic[pr][pc] = ch;
  };
  if (f.plan != nullptr) {
    for (std::uint32_t i = 0; i < f.plan->poses._length; ++i) {
      put(f.plan->poses._buffer[i].pose.position.x, f.plan->poses._buffer[i].pose.position.y, '*');
    }
  }
  if (s.goal_active) put(s.goal_x_m, s.goal_y_m, 'G');
  put(s.x_m, s.y_m, '@');
  out.push_back(
      fmt("map %ux%u cells at %.2f m, origin (%.1f, %.1f); # occupied . free * plan @ robot G goal",
          m.info.width, m.info.height, res, ox, oy));
  out.push_back("+" + std::string(f.map_cols, '-') + "+");
  for (auto& row : pic) out.push_back("|" + row + "|");
  out.push_back("+" + std::string(f.map_cols, '-') + "+");
}

}  // namespace

std::vector<std::string> render_top(const TopFrame& f) {
  std::vector<std::string> out;
  if (f.status == nullptr) {
    out.push_back("ramp top: waiting for rt/ramp/status ...");
    return out;
  }
  const auto& s = *f.status;
  out.push_back(fmt("ramp top  [%s] %s  (pipeline %s)", health_name(s.health),
                    s.state == nullptr ? "" : s.state, s.pipeline == nullptr ? "" : s.pipeline));
  out.push_back(fmt("wheels L %+5.2f R %+5.2f m/s   pose x %.2f y %.2f yaw %+.2f rad", s.left_mps,
                    s.right_mps, s.x_m, s.y_m, s.yaw_rad));
  std::string goal = s.goal_active ? fmt("goal (%.1f, %.1f)", s.goal_x_m, s.goal_y_m) : "no goal";
  if (s.goal_rejection != nullptr && s.goal_rejection[0] != '\0') {
    goal += std::string("   last goal rejected: ") + s.goal_rejection;
  }
  out.push_back(goal + fmt("   cycles %llu overruns %llu",
                           static_cast<unsigned long long>(s.cycles),
                           static_cast<unsigned long long>(s.overruns)));
  out.push_back(fmt("%-16s %9s %9s %9s %9s", "stage [ms]", "last", "p50", "p99", "max"));
  for (std::uint32_t i = 0; i < s.stages._length; ++i) {
    const auto& t = s.stages._buffer[i];
    out.push_back(
        fmt("%-16s %9.3f %9.3f %9.3f %9.3f", t.name, t.last_ms, t.p50_ms, t.p99_ms, t.max_ms));
  }
  std::string line;
  for (std::uint32_t i = 0; i < s.counters._length; ++i) {
    const auto& c = s.counters._buffer[i];
    if (c.value == 0) continue;
    const std::string item = fmt("%s %llu  ", c.name, static_cast<unsigned long long>(c.value));
    if (line.size() + item.size() > 100) {
      out.push_back(line);
      line.clear();
    }
    line += item;
  }
  if (!line.empty()) out.push_back(line);
  if (f.map != nullptr) draw_map(f, out);
  return out;
}

}  // namespace ramp::app::dds
