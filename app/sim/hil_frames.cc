#include "app/sim/hil_frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "app/io/image_io.hpp"
#include "app/sim/vehicle.hpp"

namespace ramp::sim {
namespace {

struct Crop {
  int col0 = 0, row0 = 0, cols = 0, rows = 0;
};

// The bounding box of the known cells: the map is a 100 m square, the robot
// sees a fraction of it, and the frames stay small.
Crop known_box(const RobotMap& m) {
  int c0 = m.cols, r0 = m.rows, c1 = -1, r1 = -1;
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 0; c < m.cols; ++c) {
      if (m.cells[static_cast<std::size_t>(r) * m.cols + c] < 0) continue;
      c0 = std::min(c0, c);
      c1 = std::max(c1, c);
      r0 = std::min(r0, r);
      r1 = std::max(r1, r);
    }
  }
  if (c1 < 0) return {};
  return {c0, r0, c1 - c0 + 1, r1 - r0 + 1};
}

}  // namespace

HilFrameRecorder::HilFrameRecorder(const std::string& dir, double period_s)
    : dir_(dir), period_s_(period_s) {
  std::filesystem::create_directories(dir_);
  index_.open(dir_ + "/frames.csv");
  plans_.open(dir_ + "/plans.csv");
  rollouts_.open(dir_ + "/rollouts.csv");
  if (!index_ || !plans_ || !rollouts_)
    throw std::runtime_error("cannot write frames into " + dir_);
  index_ << "frame,t_s,x_m,y_m,yaw_rad,map_file,origin_x_m,origin_y_m,resolution_m\n";
  plans_ << "frame,x_m,y_m\n";
  rollouts_ << "frame,rollout,x_m,y_m,cost\n";
}

bool HilFrameRecorder::offer(double t_s, const VehicleState& st, const RobotMap& map,
                             const RobotPlan& plan, const RobotRollouts& rollouts) {
  if (t_s + 1e-9 < next_s_) return false;
  next_s_ += period_s_;
  const Eigen::Vector3d heading = st.rotation * Eigen::Vector3d::UnitX();
  std::string map_file;
  Crop box;
  if (map.samples > 0 && map.cells.size() == static_cast<std::size_t>(map.cols) * map.rows) {
    box = known_box(map);
  }
  if (box.cols > 0) {
    std::vector<std::uint8_t> cells(static_cast<std::size_t>(box.cols) * box.rows);
    for (int r = 0; r < box.rows; ++r) {
      for (int c = 0; c < box.cols; ++c) {
        const auto v = map.cells[static_cast<std::size_t>(box.row0 + r) * map.cols + box.col0 + c];
        cells[static_cast<std::size_t>(r) * box.cols + c] = static_cast<std::uint8_t>(v);
      }
    }
    char name[32];
    std::snprintf(name, sizeof name, "map_%04d.npy", frame_);
    map_file = name;
    app::write_npy(dir_ + "/" + map_file, box.rows, box.cols, cells);
  }
  index_ << frame_ << ',' << t_s << ',' << st.position_m.x() << ',' << st.position_m.y() << ','
         << std::atan2(heading.y(), heading.x()) << ',' << map_file << ','
         << map.origin_x_m + box.col0 * map.resolution_m << ','
         << map.origin_y_m + box.row0 * map.resolution_m << ',' << map.resolution_m << '\n';
  for (const auto& [x, y] : plan.xy_m) plans_ << frame_ << ',' << x << ',' << y << '\n';
  for (const auto& q : rollouts.points) {
    rollouts_ << frame_ << ',' << q.rollout << ',' << q.x_m << ',' << q.y_m << ',' << q.cost
              << '\n';
  }
  ++frame_;
  return true;
}

}  // namespace ramp::sim
