// Hardware in the loop: the unmodified `ramp run` binary as its own process
// (or a ramp on another computer: HilTarget), driven by the simulated vehicle
// through the robot's real interfaces only:
//   - Velodyne data packets over UDP to 127.0.0.1 or the target (LidarSim,
//     UdpPacketSink), sent as the simulated lasers complete them;
//   - the CAN wheel protocol over the seqpacket socket transport or SocketCAN,
//     the simulator being the two CiA 402 drives (CanDrives);
//   - odometry on rt/odom and the goal on rt/goal_pose over DDS, the robot's
//     rt/ramp/status read back (HilDds).
// Physics steps 1 ms at a time paced to the wall clock at a real-time
// priority above ramp's (hil_realtime.hpp); lateness is measured, never
// skipped over, and a stall pauses the simulated world. The trial clock
// starts when the robot is ready (drives enabled, odometry and LiDAR seen in
// its status) and the goal is published; the outcome detector and the trial
// result are SIL's.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "app/config/settings.hpp"
#include "app/sim/hil_dds.hpp"
#include "app/sim/hil_realtime.hpp"
#include "app/sim/scenario.hpp"
#include "app/sim/sil.hpp"

namespace ramp::sim {

class CanDrives;
class ChildProcess;
class UdpPacketSink;
struct VehicleState;

// What a fault drill sees and may break, once per physics step of the trial.
struct HilStep {
  double t_s;                          // trial time
  double late_ms;                      // how late this step ran behind the wall clock
  const VehicleState& state;           // the physics
  ChildProcess& ramp;                  // e.g. send(SIGKILL); drills need a local ramp
  UdpPacketSink& lidar;                // set_muted(): the LiDAR goes silent
  CanDrives& drives;                   // drives().inject_fault(), faults().silent
  bool& odometry_stopped;              // true: nothing is published on rt/odom
  Eigen::Vector3d& odometry_offset_m;  // added to every published pose (a jumped estimator)
  bool& end_trial;                     // true: the trial ends after this step
};

// A ramp on another computer (`ramp-sim hil --target-*`): the bench does not
// start it, but writes the settings it must run (out_dir/ramp.yaml) and
// waits up to ready_timeout_s for it. Empty lidar: the bench starts ramp.
struct HilTarget {
  std::string lidar_address;  // where the LiDAR packets go
  int lidar_port = 0;         // ramp's lidar.data_port (position packets: + 1)
  std::string can_interface;  // the drives on this SocketCAN interface, or else
  std::string can_socket;     // on the seqpacket transport at this path (default: out_dir)
  [[nodiscard]] bool remote() const noexcept { return !lidar_address.empty(); }
};

struct HilOptions {
  std::string ramp_binary;              // the onboard binary
  std::string out_dir;                  // ramp.yaml, ramp.log, can.sock
  std::string cyclone_uri;              // CYCLONEDDS_URI for both processes (loopback)
  double ready_timeout_s = 30.0;        // start-up of the robot, wall clock
  std::vector<std::string> ramp_args;   // more `ramp run` options
  std::function<void(HilStep&)> drill;  // called every trial step when set
  std::string frames_dir;         // set: the robot's map and plan every 0.5 s (hil_frames.hpp)
  bool progress = false;          // a progress line per simulated second on stdout
  std::string record_dir;         // set: ramp.mcap (the robot's --record) and ground_truth.mcap
  HilTarget target;               // remote(): drive a ramp the bench did not start
  PhysicsPlacement physics;       // kPlacementAuto: above ramp's priorities, the last CPU
  double max_catch_up_s = 0.010;  // later steps pause the world (PhysicsPacer)
  RealTimeLimits limits;          // beyond them the trial is `invalid`
};

struct HilResult {
  TrialResult trial;
  RealTimeStats real_time;
  bool ready = false;          // the robot came up and took the goal
  std::string physics_thread;  // how the physics ran, e.g. "SCHED_FIFO 86 on CPU 1"
  double startup_s = 0.0;      // wall time from spawning ramp to the trial start
  RobotStatus robot;           // its last rt/ramp/status
  std::vector<std::pair<double, std::string>> robot_states;  // trial time, each new state
  int ramp_exit = -1;  // exit status (128 + signal when killed)
  std::uint64_t packets_sent = 0, packets_failed = 0, odometry_published = 0;
  std::uint64_t can_frames_received = 0, drive_watchdog_stops = 0, master_loss_reactions = 0;
};

// Settings as the HIL robot runs them: sil_settings() plus free loopback
// ports, the CAN socket in out_dir and a DDS domain of this process's own.
app::Settings hil_settings(const app::Settings& robot, const Scenario& s, std::uint64_t seed,
                           const std::string& out_dir);
// The same for a ramp on another computer: its LiDAR port and source
// allowlist (this computer's address towards it), its CAN link as the
// target says, and the robot config's own DDS domain.
app::Settings hil_target_settings(const app::Settings& robot, const Scenario& s, std::uint64_t seed,
                                  const std::string& out_dir, const HilTarget& target);

// One real-time trial in stages: set up the bench, start (or wait for) the
// robot, run the physics loop, collect the figures, judge the real time (a
// trial beyond opt.limits is `invalid`). Configuration errors throw; a robot
// that never comes up gives ready = false and the outcome at the moment it
// gave up.
// Stage 5 of run_hil: a trial beyond the limits becomes `invalid`, its
// stand_reason the figures and what the robot's outcome would have been.
void judge_real_time(const RealTimeLimits& limits, HilResult& out);

HilResult run_hil(const Scenario& scenario, const app::Settings& hil, std::uint64_t seed,
                  const std::string& pipeline_label, const std::string& base_dir,
                  const HilOptions& opt);

}  // namespace ramp::sim
