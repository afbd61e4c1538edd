#include "app/io/map_writer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "app/io/image_io.hpp"

namespace ramp::app {

void write_map_dir(const std::string& dir, const core::TerrainMap& map, const MapOverlay& overlay) {
  const int w = map.width, h = map.height;
  const auto cells = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (map.state.size() != cells || overlay.ground_mask.size() != cells ||
      overlay.obstacle_height_m.size() != cells) {
    throw std::runtime_error(dir + ": map and overlay sizes disagree");
  }
  std::filesystem::create_directories(dir);
  const std::string base = dir + "/";

  // Images have the top row first: flip y.
  std::vector<std::uint8_t> grey(cells);
  std::vector<Rgb> rgb(cells);
  const double span = std::max(1e-3, overlay.band_high_m - overlay.band_low_m);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t src = map.index(c, r);
      const std::size_t dst = static_cast<std::size_t>(h - 1 - r) * static_cast<std::size_t>(w) +
                              static_cast<std::size_t>(c);
      const core::CellState s = map.state[src];
      grey[dst] = s == core::CellState::kFree ? 254 : s == core::CellState::kOccupied ? 0 : 205;
      Rgb px = s == core::CellState::kFree ? Rgb{215, 215, 215} : Rgb{110, 110, 110};
      if (s == core::CellState::kOccupied) {
        const float oh = overlay.obstacle_height_m[src];
        const double u =
            std::isnan(oh) ? 0.0 : std::clamp((oh - overlay.band_low_m) / span, 0.0, 1.0);
        px = Rgb{static_cast<std::uint8_t>(255.0 * (1.0 - u)), static_cast<std::uint8_t>(255.0 * u),
                 255};
      } else if (overlay.ground_mask[src]) {
        px = Rgb{140, 85, 40};
      }
      rgb[dst] = px;
    }
  }
  write_pgm(base + "map.pgm", w, h, grey);
  write_png(base + "map.png", w, h, rgb);
  {
    std::ofstream yaml(base + "map.yaml");
    if (!yaml) throw std::runtime_error(base + "map.yaml: cannot open for writing");
    yaml.precision(10);
    yaml << "image: map.pgm\nmode: trinary\nresolution: " << map.resolution_m << "\norigin: ["
         << map.origin_x_m << ", " << map.origin_y_m
         << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    if (!yaml) throw std::runtime_error(base + "map.yaml: write failed");
  }
  write_npy(base + "elevation.npy", h, w, map.elevation_m);
  write_npy(base + "slope.npy", h, w, map.slope_rad);
  write_npy(base + "ascent_yaw.npy", h, w, map.ascent_yaw_rad);
  write_npy(base + "ground_mask.npy", h, w, overlay.ground_mask);
}

}  // namespace ramp::app
