#include "app/sim/terrain_scan.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ramp::sim {
namespace {

constexpr std::size_t kPointBytes = 16;          // float32 x, y, z, intensity
constexpr std::size_t kMaxScanBytes = 1u << 28;  // 16 M points: more than any one frame
constexpr std::uint32_t kClassMask = 0xFFFF;
constexpr int kSmoothPasses = 2;  // two box passes: a tent, no ringing

std::vector<unsigned char> read_bytes(const std::string& path, const char* key) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error(std::string("terrain.") + key + ": cannot open '" + path + "'");
  const std::streamoff size = in.tellg();
  if (size < 0 || static_cast<std::size_t>(size) > kMaxScanBytes) {
    throw std::runtime_error(std::string("terrain.") + key + ": '" + path + "' has " +
                             std::to_string(size) + " bytes, allowed: at most " +
                             std::to_string(kMaxScanBytes));
  }
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(bytes.data()), size);
  if (!in) throw std::runtime_error(std::string("terrain.") + key + ": cannot read '" + path + "'");
  return bytes;
}

// Little-endian on disk, whatever the host.
std::uint32_t le32(const unsigned char* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

// Median z of the points nearest each grid sample; NaN where none is.
std::vector<float> sample_medians(const std::vector<ScanPoint>& points, const Heightfield& g) {
  std::vector<std::pair<std::size_t, float>> binned;
  binned.reserve(points.size());
  for (const ScanPoint& p : points) {
    const double u = std::round((p.x_m - g.x0_m) / g.resolution_m);
    const double v = std::round((p.y_m - g.y0_m) / g.resolution_m);
    if (u < 0 || v < 0 || u >= g.cols || v >= g.rows) continue;
    binned.emplace_back(static_cast<std::size_t>(v) * g.cols + static_cast<std::size_t>(u), p.z_m);
  }
  std::sort(binned.begin(), binned.end());
  std::vector<float> z(g.z_m.size(), std::nanf(""));
  for (std::size_t a = 0; a < binned.size();) {
    std::size_t b = a;
    while (b < binned.size() && binned[b].first == binned[a].first) ++b;
    z[binned[a].first] = binned[a + (b - a) / 2].second;
    a = b;
  }
  return z;
}

// Holes filled from the outside in, one ring at a time: each sample of a
// ring takes the mean of its filled 8-neighbours of earlier rings, so the
// fill is continuous and order-independent.
void fill_holes(std::vector<float>& z, int cols, int rows) {
  std::vector<std::size_t> ring, next;
  std::vector<char> queued(z.size(), 0);
  const auto for_neighbours = [&](std::size_t i, auto&& f) {
    const int c = static_cast<int>(i % cols), r = static_cast<int>(i / cols);
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const int nc = c + dc, nr = r + dr;
        if ((dc || dr) && nc >= 0 && nr >= 0 && nc < cols && nr < rows) {
          f(static_cast<std::size_t>(nr) * cols + nc);
        }
      }
    }
  };
  const auto enqueue_holes_around = [&](std::size_t i, std::vector<std::size_t>& out) {
    for_neighbours(i, [&](std::size_t n) {
      if (std::isnan(z[n]) && !queued[n]) {
        queued[n] = 1;
        out.push_back(n);
      }
    });
  };
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (!std::isnan(z[i])) enqueue_holes_around(i, ring);
  }
  std::vector<float> filled;
  while (!ring.empty()) {
    filled.assign(ring.size(), 0.0f);
    for (std::size_t k = 0; k < ring.size(); ++k) {
      double sum = 0.0;
      int n_known = 0;
      for_neighbours(ring[k], [&](std::size_t n) {
        if (!std::isnan(z[n])) {
          sum += z[n];
          ++n_known;
        }
      });
      filled[k] = static_cast<float>(sum / n_known);
    }
    next.clear();
    for (std::size_t k = 0; k < ring.size(); ++k) z[ring[k]] = filled[k];
    for (const std::size_t i : ring) enqueue_holes_around(i, next);
    ring.swap(next);
  }
}

// Box mean over +-radius samples along one axis (the window clipped at the edges).
void box_pass(std::vector<float>& z, int cols, int rows, int radius, bool along_x) {
  const int n = along_x ? cols : rows, lines = along_x ? rows : cols;
  std::vector<double> prefix(static_cast<std::size_t>(n) + 1);
  for (int line = 0; line < lines; ++line) {
    const auto at = [&](int k) -> float& {
      return along_x ? z[static_cast<std::size_t>(line) * cols + k]
                     : z[static_cast<std::size_t>(k) * cols + line];
    };
    for (int k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + at(k);
    for (int k = 0; k < n; ++k) {
      const int lo = std::max(0, k - radius), hi = std::min(n - 1, k + radius);
      at(k) = static_cast<float>((prefix[hi + 1] - prefix[lo]) / (hi - lo + 1));
    }
  }
}

}  // namespace

bool parse_ground_classes(const std::string& text, std::vector<std::uint32_t>& out) {
  std::string spaced = text;
  std::replace(spaced.begin(), spaced.end(), ',', ' ');
  std::istringstream in(spaced);
  out.clear();
  for (std::string word; in >> word;) {
    if (word.size() > 5 || word.find_first_not_of("0123456789") != std::string::npos) return false;
    const unsigned long id = std::stoul(word);
    if (id > kClassMask) return false;
    out.push_back(static_cast<std::uint32_t>(id));
  }
  return !out.empty();
}

std::vector<ScanPoint> read_scan_ground(const TerrainParams& t, const std::string& bin_path,
                                        const std::string& label_path) {
  std::vector<std::uint32_t> classes;
  if (!parse_ground_classes(t.scan_ground_classes, classes)) {
    throw std::runtime_error("terrain.scan_ground_classes: found '" + t.scan_ground_classes +
                             "', allowed: class ids in [0, 65535] separated by spaces or commas");
  }
  std::array<bool, kClassMask + 1> ground{};
  for (const std::uint32_t c : classes) ground[c] = true;
  const std::vector<unsigned char> bin = read_bytes(bin_path, "scan_file");
  const std::vector<unsigned char> label = read_bytes(label_path, "scan_label_file");
  const std::size_t n = bin.size() / kPointBytes;
  if (bin.size() % kPointBytes != 0) {
    throw std::runtime_error("terrain.scan_file: '" + bin_path + "' has " +
                             std::to_string(bin.size()) + " bytes, allowed: 16 a point");
  }
  if (label.size() != n * 4) {
    throw std::runtime_error("terrain.scan_label_file: '" + label_path + "' has " +
                             std::to_string(label.size()) + " bytes, allowed: 4 a point of '" +
                             bin_path + "' (" + std::to_string(bin.size()) + " bytes, 16 a point)");
  }
  std::vector<ScanPoint> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (!ground[le32(&label[4 * i]) & kClassMask]) continue;
    const unsigned char* p = &bin[kPointBytes * i];
    const auto x = std::bit_cast<float>(le32(p)), y = std::bit_cast<float>(le32(p + 4)),
               z = std::bit_cast<float>(le32(p + 8));
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
    if (x == 0.0f && y == 0.0f && z == 0.0f) continue;  // no return
    if (std::hypot(x, y) > t.scan_max_range_m) continue;
    out.push_back({static_cast<float>(x + t.scan_x_m), y, z});
  }
  return out;
}

void rasterise_scan(const TerrainParams& t, const std::vector<ScanPoint>& points,
                    Heightfield& grid) {
  std::vector<float> z = sample_medians(points, grid);
  if (std::all_of(z.begin(), z.end(), [](float v) { return std::isnan(v); })) {
    throw std::runtime_error("terrain.scan_file: no ground point of the scan lies on the terrain");
  }
  fill_holes(z, grid.cols, grid.rows);
  const int radius = static_cast<int>(std::lround(t.scan_smooth_m / grid.resolution_m));
  if (radius > 0) {
    for (int pass = 0; pass < kSmoothPasses; ++pass) {
      box_pass(z, grid.cols, grid.rows, radius, true);
      box_pass(z, grid.cols, grid.rows, radius, false);
    }
  }
  grid.z_m = std::move(z);
  const double origin_m = grid.height_m(0.0, 0.0);
  for (float& v : grid.z_m) v = static_cast<float>(v - origin_m);
}

}  // namespace ramp::sim
