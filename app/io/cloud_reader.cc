#include "app/io/cloud_reader.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "app/io/pcd_header.hpp"

namespace ramp::app {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void set_coordinate(core::LidarPoint& p, int k, double v) {
  float* dst[4] = {&p.x_m, &p.y_m, &p.z_m, &p.intensity};
  *dst[k] = static_cast<float>(v);
}

void read_pcd_ascii(const std::string& path, const std::string& bytes, const PcdHeader& h,
                    const PcdLayout& l, std::vector<core::LidarPoint>& pts) {
  std::istringstream body(bytes.substr(h.data_offset));
  std::vector<double> row(l.tokens);
  for (std::size_t i = 0; i < h.points; ++i) {
    for (auto& v : row) {
      std::string tok;
      if (!(body >> tok)) fail(path, "ascii data ends before POINTS points");
      v = std::strtod(tok.c_str(), nullptr);  // accepts nan / inf
    }
    for (int k = 0; k < 4; ++k) {
      if (l.want[k] >= 0) {
        set_coordinate(pts[i], k, row[l.token_at[static_cast<std::size_t>(l.want[k])]]);
      }
    }
  }
}

void read_pcd_binary(const std::string& path, const std::string& bytes, const PcdHeader& h,
                     const PcdLayout& l, std::vector<core::LidarPoint>& pts) {
  if (bytes.size() < h.data_offset + h.points * l.stride) fail(path, "binary data is truncated");
  for (std::size_t i = 0; i < h.points; ++i) {
    const char* rec = bytes.data() + h.data_offset + i * l.stride;
    for (int k = 0; k < 4; ++k) {
      if (l.want[k] < 0) continue;
      const auto f = static_cast<std::size_t>(l.want[k]);
      if (h.sizes[f] == 4) {
        float v;
        std::memcpy(&v, rec + l.byte_at[f], 4);
        set_coordinate(pts[i], k, v);
      } else {
        double v;
        std::memcpy(&v, rec + l.byte_at[f], 8);
        set_coordinate(pts[i], k, v);
      }
    }
  }
}

}  // namespace

std::vector<core::LidarPoint> read_kitti_bin(const std::string& path) {
  const std::string bytes = slurp(path);
  if (bytes.size() % 16 != 0) fail(path, "size is not a multiple of 16 bytes (x y z intensity)");
  std::vector<core::LidarPoint> pts(bytes.size() / 16);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    float v[4];
    std::memcpy(v, bytes.data() + 16 * i, sizeof v);
    pts[i].x_m = v[0];
    pts[i].y_m = v[1];
    pts[i].z_m = v[2];
    pts[i].intensity = v[3];
  }
  return pts;
}

// Header, its checks, the fields' layout, then the points in the file's encoding.
std::vector<core::LidarPoint> read_pcd(const std::string& path) {
  const std::string bytes = slurp(path);
  PcdHeader h = parse_pcd_header(path, bytes);
  check_pcd_header(path, h, bytes.size());
  const PcdLayout layout = pcd_layout(path, h);
  std::vector<core::LidarPoint> pts(h.points);
  if (h.data == "ascii") {
    read_pcd_ascii(path, bytes, h, layout, pts);
  } else if (h.data == "binary") {
    read_pcd_binary(path, bytes, h, layout, pts);
  } else {
    fail(path, "DATA " + h.data + " is not supported (ascii or binary)");
  }
  return pts;
}

std::vector<core::LidarPoint> read_cloud(const std::string& path) {
  return ends_with(path, ".pcd") ? read_pcd(path) : read_kitti_bin(path);
}

std::vector<std::uint32_t> read_labels(const std::string& path) {
  const std::string bytes = slurp(path);
  if (bytes.size() % 4 != 0) fail(path, "size is not a multiple of 4 bytes (uint32 labels)");
  std::vector<std::uint32_t> labels(bytes.size() / 4);
  if (!bytes.empty())
    std::memcpy(labels.data(), bytes.data(), bytes.size());  // empty: data() may be null
  return labels;
}

}  // namespace ramp::app
