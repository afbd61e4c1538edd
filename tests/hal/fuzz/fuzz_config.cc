// Configuration-time parsers: the Ouster metadata (nlohmann-json) and the
// Velodyne calibration YAML. They may throw std::runtime_error, nothing else.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "ramp/hal/lidar/ouster_decoder.hpp"
#include "ramp/hal/lidar/velodyne_calibration.hpp"

using namespace ramp::hal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const OusterMetadata m = parse_ouster_metadata(text);
    if (m.columns_per_frame * m.pixels_per_column <= 4096 * 16) {
      LidarParams p;
      p.model = LidarModel::kOuster;
      OusterDecoder dec(p, m);
    }
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  try {
    (void)parse_velodyne_calibration(text);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
