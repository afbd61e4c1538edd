#include "app/io/cloud_reader.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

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

std::vector<core::LidarPoint> read_pcd(const std::string& path) {
  const std::string bytes = slurp(path);
  std::istringstream header(bytes);
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  std::size_t points = 0;
  std::string data, line;
  std::size_t data_offset = 0;
  while (std::getline(header, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "FIELDS") {
      for (std::string f; ls >> f;) fields.push_back(f);
    } else if (key == "SIZE") {
      for (int s; ls >> s;) sizes.push_back(s);
    } else if (key == "TYPE") {
      for (char t; ls >> t;) types.push_back(t);
    } else if (key == "COUNT") {
      for (int c; ls >> c;) counts.push_back(c);
    } else if (key == "POINTS") {
      ls >> points;
    } else if (key == "DATA") {
      ls >> data;
      // A DATA line without its newline leaves the stream at EOF, where
      // tellg() is -1: no point data follows (found by the fuzzer).
      const auto at = header.tellg();
      if (at < 0) fail(path, "DATA line is not terminated: no point data follows");
      data_offset = static_cast<std::size_t>(at);
      break;
    }
  }
  if (data.empty()) fail(path, "no DATA line: not a PCD file");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types.size() != fields.size() ||
      counts.size() != fields.size()) {
    fail(path, "FIELDS, SIZE, TYPE and COUNT disagree");
  }
  for (std::size_t f = 0; f < fields.size(); ++f) {
    if (sizes[f] <= 0 || sizes[f] > 8 || counts[f] <= 0 || counts[f] > 65536) {
      fail(path, "field " + fields[f] + " has a bad SIZE or COUNT");
    }
  }
  // Every point takes at least one byte of the file: a POINTS count beyond
  // that is a corrupt header, refused before anything is allocated.
  if (points > bytes.size()) fail(path, "POINTS exceeds what the file can hold");
  // Byte offset (binary) and token index (ascii) of each field we use.
  int want[4] = {-1, -1, -1, -1};
  std::vector<std::size_t> byte_at(fields.size()), token_at(fields.size());
  std::size_t stride = 0, tokens = 0;
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (std::size_t f = 0; f < fields.size(); ++f) {
    byte_at[f] = stride;
    token_at[f] = tokens;
    stride += static_cast<std::size_t>(sizes[f] * counts[f]);
    tokens += static_cast<std::size_t>(counts[f]);
    for (int k = 0; k < 4; ++k) {
      if (fields[f] == names[k]) {
        if (types[f] != 'F' || (sizes[f] != 4 && sizes[f] != 8)) {
          fail(path, "field " + fields[f] + " must be float32 or float64");
        }
        want[k] = static_cast<int>(f);
      }
    }
  }
  if (want[0] < 0 || want[1] < 0 || want[2] < 0) fail(path, "needs fields x, y and z");
  std::vector<core::LidarPoint> pts(points);
  auto set = [](core::LidarPoint& p, int k, double v) {
    float* dst[4] = {&p.x_m, &p.y_m, &p.z_m, &p.intensity};
    *dst[k] = static_cast<float>(v);
  };
  if (data == "ascii") {
    std::istringstream body(bytes.substr(data_offset));
    std::vector<double> row(tokens);
    for (std::size_t i = 0; i < points; ++i) {
      for (auto& v : row) {
        std::string tok;
        if (!(body >> tok)) fail(path, "ascii data ends before POINTS points");
        v = std::strtod(tok.c_str(), nullptr);  // accepts nan / inf
      }
      for (int k = 0; k < 4; ++k) {
        if (want[k] >= 0) set(pts[i], k, row[token_at[static_cast<std::size_t>(want[k])]]);
      }
    }
  } else if (data == "binary") {
    if (bytes.size() < data_offset + points * stride) fail(path, "binary data is truncated");
    for (std::size_t i = 0; i < points; ++i) {
      const char* rec = bytes.data() + data_offset + i * stride;
      for (int k = 0; k < 4; ++k) {
        if (want[k] < 0) continue;
        const auto f = static_cast<std::size_t>(want[k]);
        if (sizes[f] == 4) {
          float v;
          std::memcpy(&v, rec + byte_at[f], 4);
          set(pts[i], k, v);
        } else {
          double v;
          std::memcpy(&v, rec + byte_at[f], 8);
          set(pts[i], k, v);
        }
      }
    }
  } else {
    fail(path, "DATA " + data + " is not supported (ascii or binary)");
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
