// Reads the labelled scans of shared data/ground for tests and benchmarks
// (KITTI layout: float32 x y z intensity; labels uint32). Test-only helper.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "ramp/core/types.hpp"

namespace ramp::test {

inline std::vector<core::LidarPoint> read_kitti_bin(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::vector<float> raw;
  f.seekg(0, std::ios::end);
  const auto bytes = static_cast<std::size_t>(f.tellg());
  f.seekg(0);
  raw.resize(bytes / sizeof(float));
  f.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(bytes));
  std::vector<core::LidarPoint> pts(raw.size() / 4);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i].x_m = raw[4 * i];
    pts[i].y_m = raw[4 * i + 1];
    pts[i].z_m = raw[4 * i + 2];
    pts[i].intensity = raw[4 * i + 3];
  }
  return pts;
}

inline std::vector<std::uint32_t> read_labels(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  f.seekg(0, std::ios::end);
  const auto bytes = static_cast<std::size_t>(f.tellg());
  f.seekg(0);
  std::vector<std::uint32_t> labels(bytes / 4);
  f.read(reinterpret_cast<char*>(labels.data()), static_cast<std::streamsize>(bytes));
  return labels;
}

// The four labelled frames, relative to the shared directory.
inline const char* const kGroundFrames[] = {
    "data/ground/semantickitti/000000", "data/ground/semantickitti/000001",
    "data/ground/semantickitti/000002", "data/ground/rellis3d/000001"};

}  // namespace ramp::test
