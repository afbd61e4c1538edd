// The calibration file through yaml-cpp: the ROS drivers' and nebula's
// `lasers:` list of per-laser records, block or flow style.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ramp/hal/lidar/velodyne_calibration.hpp"

namespace ramp::hal {
namespace {

// Where a problem is: "<source>: line L, column C: <key>: <what>" (1-based).
class Problems {
 public:
  explicit Problems(const std::string& source) : source_(source) {}
  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& key,
                         const std::string& what) const {
    std::string where = source_ + ": ";
    if (!mark.is_null()) {
      where += "line " + std::to_string(mark.line + 1) + ", column " +
               std::to_string(mark.column + 1) + ": ";
    }
    throw std::runtime_error(where + (key.empty() ? "" : key + ": ") + what);
  }

 private:
  const std::string& source_;
};

// (A key that is absent gives an invalid node: only IsDefined() may be asked.)
std::string shown(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

// A finite number, or `fallback` when the key is absent.
double number(const YAML::Node& record, const std::string& path, const char* key, double fallback,
              const char* unit, const Problems& problems) {
  const YAML::Node n = record[key];
  if (!n.IsDefined()) return fallback;
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
    problems.fail(n.Mark(), path + "." + key,
                  "found " + shown(n) + ", allowed: a finite number (" + unit + ")");
  }
  return v;
}

YAML::Node parse_text(const std::string& text, const Problems& problems) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    problems.fail(e.mark, "", "YAML syntax error: " + e.msg);
  }
}

// The record's laser_id (its place in the list when absent), checked
// against the list's length and the ids seen before.
std::size_t laser_id(const YAML::Node& record, const std::string& path, std::size_t index,
                     std::vector<bool>& seen, const Problems& problems) {
  const double d = number(record, path, "laser_id", static_cast<double>(index), "index", problems);
  // Range-checked as a double: a huge one does not fit an integer.
  if (d < 0.0 || d >= static_cast<double>(seen.size()) || d != std::floor(d)) {
    problems.fail(record["laser_id"].Mark(), path + ".laser_id",
                  "found " + shown(record["laser_id"]) + ", allowed: a laser index 0.." +
                      std::to_string(seen.size() - 1));
  }
  const auto id = static_cast<std::size_t>(d);
  if (seen[id]) {
    problems.fail(record.Mark(), path + ".laser_id",
                  "laser " + std::to_string(id) + " given twice, allowed: each laser once");
  }
  seen[id] = true;
  return id;
}

}  // namespace

VelodyneCalibration parse_velodyne_calibration(const std::string& text, const std::string& source) {
  const Problems problems(source);
  const YAML::Node root = parse_text(text, problems);
  const YAML::Node lasers = root.IsMap() ? root["lasers"] : YAML::Node();
  if (!lasers.IsDefined() || !lasers.IsSequence()) {
    problems.fail(lasers.IsDefined() ? lasers.Mark() : root.Mark(), "lasers",
                  "found " + shown(lasers) + ", allowed: a list of per-laser records");
  }
  if (lasers.size() != 16 && lasers.size() != 32) {
    problems.fail(lasers.Mark(), "lasers",
                  std::to_string(lasers.size()) + " lasers, allowed: 16 or 32");
  }
  VelodyneCalibration c;
  c.lasers.resize(lasers.size());
  std::vector<bool> seen(lasers.size(), false);
  for (std::size_t i = 0; i < lasers.size(); ++i) {
    const YAML::Node record = lasers[i];
    const std::string path = "lasers[" + std::to_string(i) + "]";
    if (!record.IsMap()) {
      problems.fail(record.Mark(), path, "found " + shown(record) + ", allowed: a mapping");
    }
    LaserCalibration& l = c.lasers[laser_id(record, path, i, seen, problems)];
    l.rot_correction_rad = number(record, path, "rot_correction", 0.0, "rad", problems);
    l.vert_correction_rad = number(record, path, "vert_correction", 0.0, "rad", problems);
    l.dist_correction_m = number(record, path, "dist_correction", 0.0, "m", problems);
    l.vert_offset_m = number(record, path, "vert_offset_correction", 0.0, "m", problems);
    l.horiz_offset_m = number(record, path, "horiz_offset_correction", 0.0, "m", problems);
  }
  c.finalize();
  return c;
}

}  // namespace ramp::hal
