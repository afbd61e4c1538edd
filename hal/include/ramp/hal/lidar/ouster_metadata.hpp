// What the Ouster decoder needs from the sensor's metadata JSON.
// Configuration time: load/parse throw std::runtime_error with the reason.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "ramp/hal/lidar/ouster_packet.hpp"

namespace ramp::hal {

struct OusterMetadata {
  ouster::Profile profile = ouster::Profile::kLegacy;
  int pixels_per_column = 0;
  int columns_per_packet = 16;
  int columns_per_frame = 1024;
  int column_first = 0, column_last = 1023;  // column_window
  std::vector<double> beam_altitude_deg, beam_azimuth_deg;
  std::vector<int> pixel_shift_by_row;
  double lidar_origin_to_beam_origin_mm = 0.0;
  std::array<double, 16> lidar_to_sensor{};  // row-major 4x4, translation in mm
  std::string prod_line, lidar_mode;
  int frequency_hz = 10;
};

OusterMetadata parse_ouster_metadata(const std::string& json_text);
OusterMetadata load_ouster_metadata(const std::string& path);

}  // namespace ramp::hal
