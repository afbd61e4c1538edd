#include "ramp/hal/lidar/velodyne_calibration.hpp"

#include <algorithm>
#include <cmath>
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

VelodyneCalibration load_velodyne_calibration(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("calibration: cannot open " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_velodyne_calibration(ss.str(), path);
}

}  // namespace ramp::hal
