// hal built without yaml-cpp (the aarch64 cross build of core/rt/hal, whose
// multiarch yaml-cpp is not co-installable): calibration files are refused
// with that reason; lidar.calibration_file empty decodes with the built-in table.
#include <stdexcept>
#include <string>

#include "ramp/hal/lidar/velodyne_calibration.hpp"

namespace ramp::hal {

bool velodyne_calibration_files_supported() noexcept { return false; }

VelodyneCalibration parse_velodyne_calibration(const std::string& /*text*/,
                                               const std::string& source) {
  throw std::runtime_error(source +
                           ": this build of hal has no yaml-cpp and reads no calibration "
                           "files, allowed: lidar.calibration_file empty (the built-in table)");
}

}  // namespace ramp::hal
