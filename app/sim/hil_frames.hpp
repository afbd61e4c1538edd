// What the robot saw and meant to do during a HIL trial, for the demo's
// animation (app/sim/animate.py): every `period_s` of trial time one frame of
// the robot's newest map (rt/ramp/map), its newest plan (rt/ramp/plan), its
// newest sampled rollouts (rt/ramp/rollouts) and the simulated pose. Writes into DIR:
//   frames.csv    frame,t_s,x_m,y_m,yaw_rad,map_file,origin_x_m,origin_y_m,resolution_m
//   plans.csv     frame,x_m,y_m (the plan's poses, odom frame)
//   rollouts.csv  frame,rollout,x_m,y_m,cost (rt/ramp/rollouts: sampled
//                 rollouts, odom frame; cost -1: infeasible)
//   map_NNNN.npy  uint8 cells (255 unknown, 0 free, 100 occupied), rows from
//                 the lowest y, cropped to the cells the robot knows
// Offline I/O on the simulator's thread (it allocates and may throw), never
// in the robot's process.
#pragma once

#include <fstream>
#include <string>

#include "app/sim/hil_dds.hpp"

namespace ramp::sim {

struct VehicleState;

class HilFrameRecorder {
 public:
  HilFrameRecorder(const std::string& dir, double period_s);
  // Records a frame when t_s reached the next period; returns true then.
  bool offer(double t_s, const VehicleState& st, const RobotMap& map, const RobotPlan& plan,
             const RobotRollouts& rollouts);
  [[nodiscard]] int frames() const noexcept { return frame_; }

 private:
  std::string dir_;
  double period_s_, next_s_ = 0.0;
  int frame_ = 0;
  std::ofstream index_, plans_, rollouts_;
};

}  // namespace ramp::sim
