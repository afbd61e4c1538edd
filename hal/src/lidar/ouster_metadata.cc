#include "ramp/hal/lidar/ouster_metadata.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ramp/hal/lidar/json_value.hpp"

namespace ramp::hal {
namespace {

// A metadata integer: finite, whole and within a sane range, or a clear error
// (a double outside int's range is undefined behaviour to cast).
int metadata_int(double v, const char* key) {
  if (!std::isfinite(v) || v != std::floor(v) || v < -1e6 || v > 1e6) {
    throw std::runtime_error(std::string("metadata: ") + key + " must be an integer in [-1e6, 1e6]");
  }
  return static_cast<int>(v);
}

}  // namespace

OusterMetadata parse_ouster_metadata(const std::string& json_text) {
  const JsonValue root = JsonValue::parse(json_text);
  OusterMetadata m;
  // Firmware 2.x nests the layout in data_format; the profile key is absent
  // before 2.2 (LEGACY only).
  const JsonValue& df = root.at("data_format");
  m.pixels_per_column = metadata_int(df.at("pixels_per_column").as_number(), "pixels_per_column");
  m.columns_per_packet = metadata_int(df.at("columns_per_packet").as_number(), "columns_per_packet");
  m.columns_per_frame = metadata_int(df.at("columns_per_frame").as_number(), "columns_per_frame");
  if (const JsonValue* w = df.find("column_window")) {
    const auto v = w->as_numbers();
    if (v.size() != 2) throw std::runtime_error("metadata: column_window needs 2 numbers");
    m.column_first = metadata_int(v[0], "column_window");
    m.column_last = metadata_int(v[1], "column_window");
  } else {
    m.column_last = m.columns_per_frame - 1;
  }
  if (const JsonValue* s = df.find("pixel_shift_by_row")) {
    for (double d : s->as_numbers()) m.pixel_shift_by_row.push_back(metadata_int(d, "pixel_shift_by_row"));
  }
  if (const JsonValue* p = df.find("udp_profile_lidar")) {
    const std::string& name = p->as_string();
    if (name == "LEGACY") {
      m.profile = ouster::Profile::kLegacy;
    } else if (name == "RNG19_RFL8_SIG16_NIR16") {
      m.profile = ouster::Profile::kRng19Rfl8Sig16Nir16;
    } else {
      throw std::runtime_error("metadata: unsupported udp_profile_lidar " + name);
    }
  }
  m.beam_altitude_deg = root.at("beam_altitude_angles").as_numbers();
  m.beam_azimuth_deg = root.at("beam_azimuth_angles").as_numbers();
  m.lidar_origin_to_beam_origin_mm = root.at("lidar_origin_to_beam_origin_mm").as_number();
  const auto t = root.at("lidar_to_sensor_transform").as_numbers();
  if (t.size() != 16) throw std::runtime_error("metadata: lidar_to_sensor_transform needs 16");
  for (int i = 0; i < 16; ++i) m.lidar_to_sensor[i] = t[i];
  if (const JsonValue* p = root.find("prod_line")) m.prod_line = p->as_string();
  if (const JsonValue* p = root.find("lidar_mode")) {
    m.lidar_mode = p->as_string();
    const auto x = m.lidar_mode.find('x');
    if (x != std::string::npos) m.frequency_hz = std::atoi(m.lidar_mode.c_str() + x + 1);
  }
  const auto h = static_cast<std::size_t>(m.pixels_per_column);
  if (h == 0 || h > 256 || m.beam_altitude_deg.size() != h || m.beam_azimuth_deg.size() != h) {
    throw std::runtime_error("metadata: beam angle tables do not match pixels_per_column");
  }
  if (m.columns_per_packet <= 0 || m.columns_per_packet > 64 || m.columns_per_frame <= 0 ||
      m.columns_per_frame > 4096 || m.column_first < 0 || m.column_last >= m.columns_per_frame ||
      m.column_first > m.column_last) {
    throw std::runtime_error("metadata: bad column layout");
  }
  return m;
}

OusterMetadata load_ouster_metadata(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("metadata: cannot open " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  try {
    return parse_ouster_metadata(ss.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace ramp::hal
