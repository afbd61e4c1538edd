#include "ramp/hal/lidar/ouster_metadata.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace ramp::hal {
namespace {

using Json = nlohmann::json;

// Lookups that name the key when it is missing or of the wrong type (what
// nlohmann's own exceptions do not say in a user's terms).
const Json& at(const Json& object, const char* key) {
  if (!object.is_object())
    throw std::runtime_error(std::string("json: expected an object around '") + key + "'");
  const auto it = object.find(key);
  if (it == object.end()) throw std::runtime_error(std::string("json: missing key '") + key + "'");
  return *it;
}
const Json* find(const Json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}
double as_number(const Json& v, const char* key) {
  if (!v.is_number())
    throw std::runtime_error(std::string("json: expected a number at '") + key + "'");
  return v.get<double>();
}
const std::string& as_string(const Json& v, const char* key) {
  if (!v.is_string())
    throw std::runtime_error(std::string("json: expected a string at '") + key + "'");
  return v.get_ref<const std::string&>();
}
std::vector<double> as_numbers(const Json& v, const char* key) {
  if (!v.is_array())
    throw std::runtime_error(std::string("json: expected an array at '") + key + "'");
  std::vector<double> out;
  out.reserve(v.size());
  for (const Json& x : v) out.push_back(as_number(x, key));
  return out;
}

double number_at(const Json& object, const char* key) { return as_number(at(object, key), key); }
std::vector<double> numbers_at(const Json& object, const char* key) {
  return as_numbers(at(object, key), key);
}

// A metadata integer: finite, whole and within a sane range, or a clear error
// (a double outside int's range is undefined behaviour to cast).
int metadata_int(double v, const char* key) {
  if (!std::isfinite(v) || v != std::floor(v) || v < -1e6 || v > 1e6) {
    throw std::runtime_error(std::string("metadata: ") + key +
                             " must be an integer in [-1e6, 1e6]");
  }
  return static_cast<int>(v);
}

// nlohmann-json: every error it throws becomes the runtime_error the callers
// expect, a syntax error with the byte offset of the problem.
Json parse_json(const std::string& text) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw std::runtime_error(std::string("json: syntax error at offset ") + std::to_string(e.byte) +
                             ": " + e.what());
  } catch (const Json::exception& e) {
    // Not only parse_error: a number too large for a double is out_of_range
    // (found by the fuzzer).
    throw std::runtime_error(std::string("json: ") + e.what());
  }
}

}  // namespace

OusterMetadata parse_ouster_metadata(const std::string& json_text) {
  const Json root = parse_json(json_text);
  OusterMetadata m;
  // Firmware 2.x nests the layout in data_format; the profile key is absent
  // before 2.2 (LEGACY only).
  const Json& df = at(root, "data_format");
  m.pixels_per_column = metadata_int(number_at(df, "pixels_per_column"), "pixels_per_column");
  m.columns_per_packet = metadata_int(number_at(df, "columns_per_packet"), "columns_per_packet");
  m.columns_per_frame = metadata_int(number_at(df, "columns_per_frame"), "columns_per_frame");
  if (const Json* w = find(df, "column_window")) {
    const auto v = as_numbers(*w, "column_window");
    if (v.size() != 2) throw std::runtime_error("metadata: column_window needs 2 numbers");
    m.column_first = metadata_int(v[0], "column_window");
    m.column_last = metadata_int(v[1], "column_window");
  } else {
    m.column_last = m.columns_per_frame - 1;
  }
  if (const Json* s = find(df, "pixel_shift_by_row")) {
    for (double d : as_numbers(*s, "pixel_shift_by_row"))
      m.pixel_shift_by_row.push_back(metadata_int(d, "pixel_shift_by_row"));
  }
  if (const Json* p = find(df, "udp_profile_lidar")) {
    const std::string& name = as_string(*p, "udp_profile_lidar");
    if (name == "LEGACY") {
      m.profile = ouster::Profile::kLegacy;
    } else if (name == "RNG19_RFL8_SIG16_NIR16") {
      m.profile = ouster::Profile::kRng19Rfl8Sig16Nir16;
    } else {
      throw std::runtime_error("metadata: unsupported udp_profile_lidar " + name);
    }
  }
  m.beam_altitude_deg = numbers_at(root, "beam_altitude_angles");
  m.beam_azimuth_deg = numbers_at(root, "beam_azimuth_angles");
  m.lidar_origin_to_beam_origin_mm = number_at(root, "lidar_origin_to_beam_origin_mm");
  const auto t = numbers_at(root, "lidar_to_sensor_transform");
  if (t.size() != 16) throw std::runtime_error("metadata: lidar_to_sensor_transform needs 16");
  for (int i = 0; i < 16; ++i) m.lidar_to_sensor[i] = t[i];
  if (const Json* p = find(root, "prod_line")) m.prod_line = as_string(*p, "prod_line");
  if (const Json* p = find(root, "lidar_mode")) {
    m.lidar_mode = as_string(*p, "lidar_mode");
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
