// The MuJoCo 2.2.2 adapter: the only file that includes MuJoCo. MuJoCo 3.x
// renamed the model-size options and the VFS calls; porting means this file.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/sim/vehicle.hpp"

namespace ramp::sim {
namespace {

constexpr double kStep_s = 0.001;  // fixed: 1 ms and 2 ms runs diverge in turns (FIELD-NOTES)
constexpr double kDriveTimeConstant_s = 0.05;
constexpr double kDriveIntegral_s = 0.2;
const char* const kWheelNames[4] = {"fl", "fr", "rl", "rr"};
const char* const kRockerNames[2] = {"rocker_left", "rocker_right"};
constexpr double kDeg = 180.0 / std::numbers::pi;  // MJCF joint ranges are in degrees

// The heightfield and the obstacles.
void write_terrain(std::ostringstream& x, const World& w, const Scenario& s) {
  const Heightfield& g = w.ground;
  const double rx = (g.cols - 1) * g.resolution_m / 2, ry = (g.rows - 1) * g.resolution_m / 2;
  const double relief = std::max(0.01, static_cast<double>(g.max_z_m - g.min_z_m));
  x << "<asset><hfield name='ground' nrow='" << g.rows << "' ncol='" << g.cols << "' size='" << rx
    << " " << ry << " " << relief << " 1'/></asset>\n<worldbody>\n"
    << "<geom name='ground' type='hfield' hfield='ground' pos='" << g.x0_m + rx << " "
    << g.y0_m + ry << " " << g.min_z_m << "' friction='" << s.terrain.friction
    << " 0.005 0.0001'/>\n";
  for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
    const Obstacle& o = w.obstacles[i];
    const char* type = o.shape == ObstacleShape::kSphere     ? "sphere"
                       : o.shape == ObstacleShape::kCylinder ? "cylinder"
                                                             : "box";
    x << "<geom name='obstacle" << i << "' type='" << type << "' size='" << o.half_m.x() << " "
      << (o.shape == ObstacleShape::kBox ? o.half_m.y() : o.half_m.z()) << " " << o.half_m.z()
      << "' pos='" << o.center_m.x() << " " << o.center_m.y() << " " << o.center_m.z()
      << "' friction='0.8 0.005 0.0001'/>\n";
  }
}

// Start on the ground's local plane: a flat spawn on a slope would put the
// front wheels inside the hill and launch the vehicle.
Eigen::Quaterniond spawn_attitude(const Heightfield& g, const Scenario& s, const PlatformSpec& p) {
  const double yaw = s.start.yaw_deg * std::numbers::pi / 180.0;
  const double x0 = s.start.x_m, y0 = s.start.y_m, half = p.wheelbase_m / 2;
  const double fx = std::cos(yaw), fy = std::sin(yaw);
  const double pitch = -std::atan2(
      g.height_m(x0 + half * fx, y0 + half * fy) - g.height_m(x0 - half * fx, y0 - half * fy),
      p.wheelbase_m);
  const double roll = std::atan2(
      g.height_m(x0 - fy * half, y0 + fx * half) - g.height_m(x0 + fy * half, y0 - fx * half),
      p.wheelbase_m);
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

// The four wheels, each side's pair on its rocker beam when the platform has
// them: a hinge at the axle height midway between the axles, with a token mass
// (MuJoCo needs one on a jointed body) that never collides.
void write_running_gear(std::ostringstream& x, const Scenario& s, const PlatformSpec& p) {
  const double r = p.wheel_radius_m;
  const bool rockers = p.rocker_range_rad > 0.0;
  const auto wheel = [&](int i, double wx, double wy, double wz) {
    x << "<body name='" << kWheelNames[i] << "' pos='" << wx << " " << wy << " " << wz << "'>"
      << "<joint name='" << kWheelNames[i] << "' type='hinge' axis='0 1 0' damping='0.5' armature='"
      << s.drive.reflected_inertia_kgm2 << "'/>"
      << "<geom type='sphere' size='" << r << "' mass='" << p.wheel_mass_kg << "' friction='"
      << s.terrain.friction << " 0.005 0.0001'/></body>\n";
  };
  for (int side = 0; side < 2; ++side) {  // left (+y), right
    const double wy = (side == 0 ? 0.5 : -0.5) * p.track_m;
    if (rockers) {
      x << "<body name='" << kRockerNames[side] << "' pos='0 " << wy << " " << r << "'>"
        << "<joint name='" << kRockerNames[side]
        << "' type='hinge' axis='0 1 0' limited='true' range='" << -kDeg * p.rocker_range_rad << " "
        << kDeg * p.rocker_range_rad << "' damping='" << p.rocker_damping_Nms << "'/>"
        << "<geom type='sphere' size='0.05' mass='1' contype='0' conaffinity='0'/>\n";
    }
    for (int axle = 0; axle < 2; ++axle) {  // front, rear
      wheel(2 * axle + side, (axle == 0 ? 0.5 : -0.5) * p.wheelbase_m, rockers ? 0.0 : wy,
            rockers ? 0.0 : r);
    }
    if (rockers) x << "</body>\n";
  }
}

// The differential link: one beam pitches up as the other pitches down, so
// the body takes their mean and does not flop about the pivots. MuJoCo skips
// contacts between a parent and its child only: the chassis box and its
// wheels, two bodies apart on rockers, are excluded by name.
void write_rocker_link(std::ostringstream& x) {
  x << "<equality><joint joint1='" << kRockerNames[0] << "' joint2='" << kRockerNames[1]
    << "' polycoef='0 -1 0 0 0'/></equality>\n<contact>";
  for (const char* n : kWheelNames) x << "<exclude body1='base' body2='" << n << "'/>";
  x << "</contact>\n";
}

std::string mjcf(const World& w, const Scenario& s, const PlatformSpec& p) {
  std::ostringstream x;
  x.precision(9);
  x << "<mujoco model='ramp-sim'>\n"
    << "<option timestep='" << kStep_s << "' cone='elliptic' impratio='10'/>\n"
    << "<size njmax='3000' nconmax='600'/>\n";
  write_terrain(x, w, s);
  const Eigen::Quaterniond q = spawn_attitude(w.ground, s, p);
  const double z0 = w.ground.height_m(s.start.x_m, s.start.y_m) + 0.02;
  x << "<body name='base' pos='" << s.start.x_m << " " << s.start.y_m << " " << z0 << "' quat='"
    << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << "'>\n<freejoint/>\n"
    << "<geom name='chassis' type='box' size='" << p.chassis_length_m / 2 << " "
    << p.chassis_width_m / 2 << " " << p.chassis_height_m / 2 << "' pos='0 0 "
    << p.wheel_radius_m + p.chassis_height_m / 2 << "' mass='" << p.mass_kg
    << "' friction='0.5 0.005 0.0001'/>\n";
  write_running_gear(x, s, p);
  x << "</body>\n</worldbody>\n";
  if (p.rocker_range_rad > 0.0) write_rocker_link(x);
  x << "<actuator>\n";
  for (const char* n : kWheelNames) {
    x << "<motor joint='" << n << "' ctrllimited='true' ctrlrange='" << -p.max_wheel_torque_Nm
      << " " << p.max_wheel_torque_Nm << "'/>\n";
  }
  x << "</actuator>\n</mujoco>\n";
  return x.str();
}

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};

class MujocoVehicle final : public VehicleSim {
 public:
  MujocoVehicle(const World& w, const Scenario& s, double max_wheel_mps)
      : spec_(platform_spec(s.platform)), max_wheel_mps_(max_wheel_mps) {
    const std::string xml = mjcf(w, s, spec_);
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    if (mj_makeEmptyFileVFS(vfs.get(), "world.xml", static_cast<int>(xml.size())) != 0) {
      throw std::runtime_error("MuJoCo: cannot make the in-memory model file");
    }
    const int f = mj_findFileVFS(vfs.get(), "world.xml");
    std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[f]));
    char error[1000] = {};
    model_.reset(mj_loadXML("world.xml", vfs.get(), error, sizeof error));
    mj_deleteVFS(vfs.get());
    if (!model_) throw std::runtime_error(std::string("MuJoCo refused the model: ") + error);
    // Heights go in after compiling: the MJCF declares the grid, not the data.
    const Heightfield& g = w.ground;
    const float relief = std::max(0.01f, g.max_z_m - g.min_z_m);
    for (std::size_t i = 0; i < g.z_m.size(); ++i) {
      model_->hfield_data[i] = (g.z_m[i] - g.min_z_m) / relief;
    }
    data_.reset(mj_makeData(model_.get()));
    ground_geom_ = mj_name2id(model_.get(), mjOBJ_GEOM, "ground");
    chassis_geom_ = mj_name2id(model_.get(), mjOBJ_GEOM, "chassis");
    first_obstacle_geom_ =
        w.obstacles.empty() ? -1 : mj_name2id(model_.get(), mjOBJ_GEOM, "obstacle0");
    obstacle_count_ = static_cast<int>(w.obstacles.size());
    base_body_ = mj_name2id(model_.get(), mjOBJ_BODY, "base");
    for (int i = 0; i < 4; ++i) {
      const int j = mj_name2id(model_.get(), mjOBJ_JOINT, kWheelNames[i]);
      wheel_dof_[i] = model_->jnt_dofadr[j];
    }
    // Velocity loop per wheel: gain from the wheel's share of the vehicle's
    // inertia (and the drivetrain's, reflected), so both platforms respond
    // alike; the integral holds a slope.
    const double share =
        (spec_.mass_kg / 4 + spec_.wheel_mass_kg) * spec_.wheel_radius_m * spec_.wheel_radius_m +
        s.drive.reflected_inertia_kgm2;
    kp_ = share / kDriveTimeConstant_s;
    ki_ = kp_ / kDriveIntegral_s;
    mj_forward(model_.get(), data_.get());
  }

  void set_wheel_targets(double left_mps, double right_mps) noexcept override {
    const auto clamp = [this](double v) {
      return std::isfinite(v) ? std::clamp(v, -max_wheel_mps_, max_wheel_mps_) : 0.0;
    };
    target_mps_[0] = target_mps_[2] = clamp(left_mps);
    target_mps_[1] = target_mps_[3] = clamp(right_mps);
  }

  void step() noexcept override {
    const double r = spec_.wheel_radius_m, limit = spec_.max_wheel_torque_Nm;
    for (int i = 0; i < 4; ++i) {
      const double err = target_mps_[i] / r - data_->qvel[wheel_dof_[i]];
      integral_[i] = std::clamp(integral_[i] + ki_ * err * kStep_s, -limit, limit);
      data_->ctrl[i] = std::clamp(kp_ * err + integral_[i], -limit, limit);
    }
    mj_step(model_.get(), data_.get());
  }

  double step_s() const noexcept override { return kStep_s; }

  VehicleState state() const noexcept override {
    VehicleState s;
    s.t_s = data_->time;
    const mjtNum* q = data_->qpos;  // free joint first: position, quaternion (w x y z)
    s.position_m = {q[0], q[1], q[2]};
    s.rotation = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
    s.velocity_mps = {data_->qvel[0], data_->qvel[1], data_->qvel[2]};
    for (int i = 0; i < 4; ++i) s.wheel_mps[i] = data_->qvel[wheel_dof_[i]] * spec_.wheel_radius_m;
    return s;
  }

  ContactSummary contacts() const noexcept override {
    ContactSummary c;
    for (int i = 0; i < data_->ncon; ++i) {
      const int a = data_->contact[i].geom1, b = data_->contact[i].geom2;
      const bool vehicle_a = model_->geom_bodyid[a] != 0, vehicle_b = model_->geom_bodyid[b] != 0;
      if ((a == chassis_geom_ && b == ground_geom_) || (b == chassis_geom_ && a == ground_geom_)) {
        c.chassis_ground = true;
      }
      for (const auto& [g, other_is_vehicle] : {std::pair{a, vehicle_b}, std::pair{b, vehicle_a}}) {
        const int k = g - first_obstacle_geom_;
        if (first_obstacle_geom_ >= 0 && other_is_vehicle && k >= 0 && k < obstacle_count_) {
          c.obstacle = k;
        }
      }
    }
    return c;
  }

 private:
  PlatformSpec spec_;
  double max_wheel_mps_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  int ground_geom_ = -1, chassis_geom_ = -1, first_obstacle_geom_ = -1, obstacle_count_ = 0;
  int base_body_ = -1;
  int wheel_dof_[4] = {};
  double target_mps_[4] = {};
  double integral_[4] = {};
  double kp_ = 0.0, ki_ = 0.0;
};

}  // namespace

std::unique_ptr<VehicleSim> make_mujoco_vehicle(const World& world, const Scenario& scenario,
                                                double max_wheel_mps) {
  return std::make_unique<MujocoVehicle>(world, scenario, max_wheel_mps);
}

}  // namespace ramp::sim
