#include "ramp/hal/lidar/velodyne_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace ramp::hal {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Manual tables: elevation (deg) and azimuth offset (deg, positive = fires
// later in azimuth) per laser id.
constexpr double kVlp16Elev[16] = {-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15};
constexpr double kHdl32Elev[32] = {-30.67, -9.33, -29.33, -8.00, -28.00, -6.67, -26.67, -5.33,
                                   -25.33, -4.00, -24.00, -2.67, -22.67, -1.33, -21.33, 0.00,
                                   -20.00, 1.33,  -18.67, 2.67,  -17.33, 4.00,  -16.00, 5.33,
                                   -14.67, 6.67,  -13.33, 8.00,  -12.00, 9.33,  -10.67, 10.67};
constexpr double kVlp32Elev[32] = {-25,    -1,    -1.667, -15.639, -11.31, 0,     -0.667, -8.843,
                                   -7.254, 0.333, -0.333, -6.148,  -5.333, 1.333, 0.667,  -4,
                                   -4.667, 1.667, 1,      -3.667,  -3.333, 3.333, 2.333,  -2.667,
                                   -3,     7,     4.667,  -2.333,  -2,     15,    10.333, -1.333};
constexpr double kVlp32Azim[32] = {1.4,  -4.2, 1.4,  -1.4, 1.4,  -1.4, 4.2,  -1.4, 1.4,  -4.2, 1.4,
                                   -1.4, 4.2,  -1.4, 4.2,  -1.4, 1.4,  -4.2, 1.4,  -4.2, 4.2,  -1.4,
                                   1.4,  -1.4, 1.4,  -1.4, 1.4,  -4.2, 4.2,  -1.4, 1.4,  -1.4};

// Reads "key: value" pairs out of each {...} or "- key: value" record that
// follows "lasers:". That covers both styles the drivers publish without a
// YAML library (hal links libpcap and the standard library only).
std::vector<std::vector<std::pair<std::string, std::string>>> laser_records(
    const std::string& text) {
  const auto start = text.find("lasers:");
  if (start == std::string::npos) throw std::runtime_error("calibration: no 'lasers:' key");
  std::vector<std::vector<std::pair<std::string, std::string>>> out;
  std::istringstream in(text.substr(start + 7));
  std::string line;
  bool in_lasers = true;
  while (in_lasers && std::getline(in, line)) {
    // A non-indented key other than a list item ends the lasers list.
    if (!line.empty() && line[0] != ' ' && line[0] != '-' && line[0] != '\t' && line[0] != '#' &&
        line.find(':') != std::string::npos) {
      in_lasers = false;
      break;
    }
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    for (char& c : line) {
      if (c == '{' || c == '}' || c == ',') c = '\n';
    }
    std::istringstream parts(line);
    std::string part;
    while (std::getline(parts, part)) {
      auto b = part.find_first_not_of(" \t");
      if (b == std::string::npos) continue;
      if (part[b] == '-') {
        out.emplace_back();
        b = part.find_first_not_of(" \t", b + 1);
        if (b == std::string::npos) continue;
      }
      const auto colon = part.find(':', b);
      if (colon == std::string::npos) continue;
      if (out.empty()) throw std::runtime_error("calibration: laser entry before '-'");
      std::string key = part.substr(b, colon - b);
      while (!key.empty() && key.back() == ' ') key.pop_back();
      std::string value = part.substr(colon + 1);
      out.back().emplace_back(key, value);
    }
  }
  return out;
}

double to_double(const std::string& key, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || !std::isfinite(v)) {
    throw std::runtime_error("calibration: bad number for " + key + ": '" + s + "'");
  }
  return v;
}

}  // namespace

void VelodyneCalibration::finalize() {
  if (lasers.empty()) throw std::runtime_error("calibration: no lasers");
  std::vector<int> order(lasers.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return lasers[a].vert_correction_rad < lasers[b].vert_correction_rad;
  });
  for (std::size_t r = 0; r < order.size(); ++r) lasers[order[r]].ring = static_cast<int>(r);
}

int velodyne_laser_count(LidarModel model) {
  switch (model) {
    case LidarModel::kVlp16:
      return 16;
    case LidarModel::kVlp32c:
    case LidarModel::kHdl32e:
      return 32;
    default:
      throw std::runtime_error("not a Velodyne model");
  }
}

VelodyneCalibration builtin_calibration(LidarModel model) {
  VelodyneCalibration c;
  const int n = velodyne_laser_count(model);
  c.lasers.resize(n);
  for (int i = 0; i < n; ++i) {
    auto& l = c.lasers[i];
    switch (model) {
      case LidarModel::kVlp16:
        l.vert_correction_rad = kVlp16Elev[i] * kDegToRad;
        break;
      case LidarModel::kHdl32e:
        l.vert_correction_rad = kHdl32Elev[i] * kDegToRad;
        break;
      default:
        l.vert_correction_rad = kVlp32Elev[i] * kDegToRad;
        // The drivers' rot_correction is minus the manual's azimuth offset.
        l.rot_correction_rad = -kVlp32Azim[i] * kDegToRad;
        break;
    }
  }
  c.finalize();
  return c;
}

VelodyneCalibration parse_velodyne_calibration(const std::string& text) {
  VelodyneCalibration c;
  const auto records = laser_records(text);
  c.lasers.resize(records.size());
  std::vector<bool> seen(records.size(), false);
  for (std::size_t r = 0; r < records.size(); ++r) {
    LaserCalibration l;
    long id = static_cast<long>(r);
    for (const auto& [key, value] : records[r]) {
      if (key == "laser_id") {
        const double d = to_double(key, value);
        // Range-check before the cast: a huge double does not fit a long.
        if (d < 0.0 || d >= static_cast<double>(records.size()) || d != std::floor(d)) {
          throw std::runtime_error("calibration: laser_id '" + value + "' is not a laser index");
        }
        id = static_cast<long>(d);
      } else if (key == "rot_correction") {
        l.rot_correction_rad = to_double(key, value);
      } else if (key == "vert_correction") {
        l.vert_correction_rad = to_double(key, value);
      } else if (key == "dist_correction") {
        l.dist_correction_m = to_double(key, value);
      } else if (key == "vert_offset_correction") {
        l.vert_offset_m = to_double(key, value);
      } else if (key == "horiz_offset_correction") {
        l.horiz_offset_m = to_double(key, value);
      }
    }
    if (id < 0 || id >= static_cast<long>(records.size()) || seen[id]) {
      throw std::runtime_error("calibration: laser_id " + std::to_string(id) +
                               " out of range or repeated");
    }
    seen[id] = true;
    c.lasers[id] = l;
  }
  if (c.lasers.size() != 16 && c.lasers.size() != 32) {
    throw std::runtime_error("calibration: expected 16 or 32 lasers, got " +
                             std::to_string(c.lasers.size()));
  }
  c.finalize();
  return c;
}

VelodyneCalibration load_velodyne_calibration(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("calibration: cannot open " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  try {
    return parse_velodyne_calibration(ss.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace ramp::hal
