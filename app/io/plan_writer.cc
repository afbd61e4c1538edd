#include "app/io/plan_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "app/io/image_io.hpp"

namespace ramp::app {
namespace {

const char* cell_name(core::CellState s) {
  switch (s) {
    case core::CellState::kFree:
      return "free";
    case core::CellState::kOccupied:
      return "occupied";
    case core::CellState::kUnknown:
      break;
  }
  return "unknown";
}

struct Canvas {
  int width = 0, height = 0, scale = 1;
  std::vector<Rgb> pixels;
  // Pixel of an odom position (row 0 = top = highest y).
  void put(int px, int py, Rgb c) {
    if (px >= 0 && py >= 0 && px < width && py < height) pixels[std::size_t(py) * width + px] = c;
  }
  void dot(double fx, double fy, int radius, Rgb c) {
    const int cx = static_cast<int>(std::floor(fx)), cy = static_cast<int>(std::floor(fy));
    for (int dy = -radius; dy <= radius; ++dy) {
      for (int dx = -radius; dx <= radius; ++dx) {
        if (dx * dx + dy * dy <= radius * radius) put(cx + dx, cy + dy, c);
      }
    }
  }
};

Rgb speed_colour(double v, double vmax) {
  const double f = std::clamp(vmax > 0.0 ? std::abs(v) / vmax : 0.0, 0.0, 1.0);
  return Rgb{0, static_cast<std::uint8_t>(std::lround(40 + 215 * f)),
             static_cast<std::uint8_t>(std::lround(255 * (1.0 - f)))};
}

}  // namespace

void write_plan_csv(const std::string& path, const core::Trajectory& trajectory) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  std::fprintf(f.get(), "t,x,y,yaw,v,omega,v_left,v_right,cell,slope\n");
  for (const core::TrajectoryPoint& p : trajectory.points) {
    std::fprintf(f.get(), "%.3f,%.4f,%.4f,%.5f,%.4f,%.5f,%.4f,%.4f,%s,", p.t_s, p.x_m, p.y_m,
                 p.yaw_rad, p.v_mps, p.omega_radps, p.v_left_mps, p.v_right_mps, cell_name(p.cell));
    if (std::isfinite(p.slope_rad)) {
      std::fprintf(f.get(), "%.5f\n", p.slope_rad);
    } else {
      std::fprintf(f.get(), "nan\n");
    }
  }
  if (std::ferror(f.get())) throw std::runtime_error(path + ": write failed");
}

void write_plan_png(const std::string& path, const core::TerrainMap& map,
                    const core::Trajectory& trajectory, const core::GoalPoint& goal,
                    double goal_radius_m, double max_speed_mps) {
  if (map.width <= 0 || map.height <= 0) throw std::runtime_error(path + ": empty map");
  Canvas cv;
  cv.scale = std::clamp(800 / std::max(map.width, map.height), 1, 8);
  cv.width = map.width * cv.scale;
  cv.height = map.height * cv.scale;
  cv.pixels.assign(std::size_t(cv.width) * cv.height, Rgb{});
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      const std::size_t i = map.index(c, r);
      Rgb colour{150, 150, 150};
      if (map.state[i] == core::CellState::kOccupied) {
        colour = Rgb{20, 20, 20};
      } else if (map.state[i] == core::CellState::kFree) {
        const float slope = i < map.slope_rad.size() ? map.slope_rad[i] : NAN;
        const double shade = std::isfinite(slope) ? std::min(1.0, slope / 0.8) : 0.0;
        const auto g = static_cast<std::uint8_t>(std::lround(240 - 70 * shade));
        colour = Rgb{g, g, static_cast<std::uint8_t>(std::lround(240 - 40 * shade))};
      }
      for (int dy = 0; dy < cv.scale; ++dy) {
        for (int dx = 0; dx < cv.scale; ++dx) {
          cv.put(c * cv.scale + dx, (map.height - 1 - r) * cv.scale + dy, colour);
        }
      }
    }
  }
  const double px_per_m = cv.scale / map.resolution_m;
  const auto to_px = [&](double x, double y, double& fx, double& fy) {
    fx = (x - map.origin_x_m) * px_per_m;
    fy = cv.height - (y - map.origin_y_m) * px_per_m;
  };
  double gx = 0, gy = 0;
  to_px(goal.x_m, goal.y_m, gx, gy);
  const int goal_px = std::max(2, static_cast<int>(std::lround(goal_radius_m * px_per_m)));
  for (int a = 0; a < 360; ++a) {
    const double t = a * std::numbers::pi / 180.0;
    cv.dot(gx + goal_px * std::cos(t), gy + goal_px * std::sin(t), 0, Rgb{220, 0, 220});
  }
  const int thick = std::max(1, cv.scale / 3);
  for (std::size_t i = 1; i < trajectory.points.size(); ++i) {
    const core::TrajectoryPoint& a = trajectory.points[i - 1];
    const core::TrajectoryPoint& b = trajectory.points[i];
    double ax = 0, ay = 0, bx = 0, by = 0;
    to_px(a.x_m, a.y_m, ax, ay);
    to_px(b.x_m, b.y_m, bx, by);
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(bx - ax, by - ay))));
    const Rgb colour = speed_colour(b.v_mps, max_speed_mps);
    for (int k = 0; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      cv.dot(ax + f * (bx - ax), ay + f * (by - ay), thick, colour);
    }
  }
  if (!trajectory.points.empty()) {
    double sx = 0, sy = 0;
    to_px(trajectory.points[0].x_m, trajectory.points[0].y_m, sx, sy);
    cv.dot(sx, sy, thick + 2, Rgb{230, 30, 30});
  }
  write_png(path, cv.width, cv.height, cv.pixels);
}

}  // namespace ramp::app
