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

// The header lines of a PCD file
// (https://pointclouds.org/documentation/tutorials/pcd_file_format.html) up to DATA, and where the
// point data starts.
struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  std::size_t points = 0;
  std::string data;  // "ascii" or "binary"
  std::size_t data_offset = 0;
};

// Where each of x, y, z, intensity sits in a point: byte offset (binary) and
// token index (ascii); -1 in want where the file has no such field.
struct PcdLayout {
  int want[4] = {-1, -1, -1, -1};
  std::vector<std::size_t> byte_at, token_at;
  std::size_t stride = 0, tokens = 0;
};

PcdHeader parse_pcd_header(const std::string& path, const std::string& bytes) {
  PcdHeader h;
  std::istringstream header(bytes);
  std::string line;
  while (std::getline(header, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "FIELDS") {
      for (std::string f; ls >> f;) h.fields.push_back(f);
    } else if (key == "SIZE") {
      for (int s; ls >> s;) h.sizes.push_back(s);
    } else if (key == "TYPE") {
      for (char t; ls >> t;) h.types.push_back(t);
    } else if (key == "COUNT") {
      for (int c; ls >> c;) h.counts.push_back(c);
    } else if (key == "POINTS") {
      ls >> h.points;
    } else if (key == "DATA") {
      ls >> h.data;
      // A DATA line without its newline leaves the stream at EOF, where
      // tellg() is -1: no point data follows (found by the fuzzer).
      const auto at = header.tellg();
      if (at < 0) fail(path, "DATA line is not terminated: no point data follows");
      h.data_offset = static_cast<std::size_t>(at);
      break;
    }
  }
  return h;
}

void check_pcd_header(const std::string& path, PcdHeader& h, std::size_t file_bytes) {
  if (h.data.empty()) fail(path, "no DATA line: not a PCD file");
  if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);
  if (h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size() ||
      h.counts.size() != h.fields.size()) {
    fail(path, "FIELDS, SIZE, TYPE and COUNT disagree");
  }
  for (std::size_t f = 0; f < h.fields.size(); ++f) {
    if (h.sizes[f] <= 0 || h.sizes[f] > 8 || h.counts[f] <= 0 || h.counts[f] > 65536) {
      fail(path, "field " + h.fields[f] + " has a bad SIZE or COUNT");
    }
  }
  // Every point takes at least one byte of the file: a POINTS count beyond
  // that is a corrupt header, refused before anything is allocated.
  if (h.points > file_bytes) fail(path, "POINTS exceeds what the file can hold");
}

PcdLayout pcd_layout(const std::string& path, const PcdHeader& h) {
  PcdLayout l;
  l.byte_at.resize(h.fields.size());
  l.token_at.resize(h.fields.size());
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (std::size_t f = 0; f < h.fields.size(); ++f) {
    l.byte_at[f] = l.stride;
    l.token_at[f] = l.tokens;
    l.stride += static_cast<std::size_t>(h.sizes[f] * h.counts[f]);
    l.tokens += static_cast<std::size_t>(h.counts[f]);
    for (int k = 0; k < 4; ++k) {
      if (h.fields[f] == names[k]) {
        if (h.types[f] != 'F' || (h.sizes[f] != 4 && h.sizes[f] != 8)) {
          fail(path, "field " + h.fields[f] + " must be float32 or float64");
        }
        l.want[k] = static_cast<int>(f);
      }
    }
  }
  if (l.want[0] < 0 || l.want[1] < 0 || l.want[2] < 0) fail(path, "needs fields x, y and z");
  return l;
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
