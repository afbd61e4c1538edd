// ramp-sim hil: one real-time hardware-in-the-loop trial of the ramp binary,
// then (unless --no-sil) the SIL trial of the same scenario, settings and
// seed, and a table of how far apart they are.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/sim/commands.hpp"
#include "app/sim/experiment.hpp"
#include "app/sim/hil.hpp"
#include "app/sim/install_paths.hpp"
#include "app/sim/pipeline.hpp"

namespace ramp::sim {
namespace {

std::string fixed(double v, int digits = 2) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string difference(double hil, double sil) {
  if (!std::isfinite(hil) || !std::isfinite(sil)) return "-";
  std::string d = (hil >= sil ? "+" : "") + fixed(hil - sil);
  if (std::abs(sil) > 1e-9)
    d += " (" + std::string(hil >= sil ? "+" : "") + fixed(100.0 * (hil - sil) / sil, 1) + "%)";
  return d;
}

double time_to_goal(const TrialResult& r) {
  return r.report.outcome == Outcome::kGoal ? r.report.t_s : NAN;
}

// First trace time at walking pace: how long the goal took to become motion.
// From when the body first stands: it settles onto the ground in the first
// steps, and a HIL trace's first point read 0.59 m/s with the body at rest.
double starts_moving(const TrialResult& r) {
  bool stood = false;
  for (const auto& p : r.trace) {
    if (stood && p.speed_mps > 0.2) return p.t_s;
    stood = stood || p.speed_mps <= 0.2;
  }
  return NAN;
}

const char* name_of(Outcome o) { return kOutcomeNames[static_cast<std::size_t>(o)].first.data(); }

std::string comparison_table(const TrialResult& sil, const TrialResult& hil) {
  std::ostringstream t;
  const auto& so = sil.report;
  const auto& ho = hil.report;
  const Eigen::Vector2d sp = sil.trace.empty()
                                 ? Eigen::Vector2d::Zero()
                                 : Eigen::Vector2d(sil.trace.back().x_m, sil.trace.back().y_m);
  const Eigen::Vector2d hp = hil.trace.empty()
                                 ? Eigen::Vector2d::Zero()
                                 : Eigen::Vector2d(hil.trace.back().x_m, hil.trace.back().y_m);
  t << "| " << sil.scenario << " " << sil.pipeline << " seed " << sil.seed
    << " | SIL | HIL | HIL - SIL |\n|---|---|---|---|\n";
  t << "| outcome | " << name_of(so.outcome) << " at " << fixed(so.t_s) << " s | "
    << name_of(ho.outcome) << " at " << fixed(ho.t_s) << " s | "
    << (so.outcome == ho.outcome ? "same" : "different") << " |\n";
  t << "| time to goal [s] | " << fixed(time_to_goal(sil)) << " | " << fixed(time_to_goal(hil))
    << " | " << difference(time_to_goal(hil), time_to_goal(sil)) << " |\n";
  t << "| moving (> 0.2 m/s) after [s] | " << fixed(starts_moving(sil), 1) << " | "
    << fixed(starts_moving(hil), 1) << " | " << difference(starts_moving(hil), starts_moving(sil))
    << " |\n";
  t << "| average speed [m/s] | " << fixed(sil.avg_speed_mps) << " | " << fixed(hil.avg_speed_mps)
    << " | " << difference(hil.avg_speed_mps, sil.avg_speed_mps) << " |\n";
  t << "| max speed [m/s] | " << fixed(sil.max_speed_mps) << " | " << fixed(hil.max_speed_mps)
    << " | " << difference(hil.max_speed_mps, sil.max_speed_mps) << " |\n";
  t << "| final position (x, y) [m] | " << fixed(sp.x(), 1) << ", " << fixed(sp.y(), 1) << " | "
    << fixed(hp.x(), 1) << ", " << fixed(hp.y(), 1) << " | " << fixed((hp - sp).norm())
    << " m apart |\n";
  t << "| plan median / max [ms] | " << fixed(sil.plan_ms_median) << " / " << fixed(sil.plan_ms_max)
    << " | " << fixed(hil.plan_ms_median) << " / " << fixed(hil.plan_ms_max) << " | |\n";
  return t.str();
}

std::string hil_report(const HilResult& h) {
  std::ostringstream s;
  const auto& rt = h.real_time;
  s << "HIL: robot " << (h.ready ? "ready" : "NOT ready") << " after " << fixed(h.startup_s)
    << " s; " << rt.steps << " physics steps, " << rt.late_steps << " started > 1 ms late in "
    << rt.stalls << " stalls (> 10 ms); lateness median " << fixed(rt.lateness_median_ms, 3)
    << " ms, p99 " << fixed(rt.lateness_p99_ms, 3) << " ms, max " << fixed(rt.lateness_max_ms, 1)
    << " ms; " << fixed(rt.sim_per_wall, 3) << " simulated s per wall s; world paused "
    << fixed(rt.paused_s, 3) << " s; physics thread " << h.physics_thread << "\n";
  s << "HIL wires: " << h.packets_sent << " LiDAR packets sent (" << h.packets_failed
    << " failed), " << h.odometry_published << " odometry samples, " << h.can_frames_received
    << " CAN frames from the robot; drive command-timeout stops " << h.drive_watchdog_stops
    << ", heartbeat-loss reactions " << h.master_loss_reactions << "; ramp exit " << h.ramp_exit
    << "\n";
  s << "robot status: " << h.robot.samples << " received, last '" << h.robot.state
    << "', goal_active " << h.robot.goal_active << ", pose " << fixed(h.robot.x_m) << ", "
    << fixed(h.robot.y_m) << ", cycles " << h.robot.cycles << ", overruns " << h.robot.overruns
    << "\nrobot states (trial time):";
  for (const auto& [t, state] : h.robot_states) s << "\n  " << fixed(t) << " s  " << state;
  return s.str() + "\n";
}

void write_result(const std::string& dir, const TrialResult& r) {
  std::filesystem::create_directories(dir);
  write_trials_csv(dir + "/trials.csv", {r});
  write_trace_csv(dir + "/trace.csv", r);
}

}  // namespace

int run_hil_command(const Options& o) {
  HilOptions h;
  h.ramp_binary = o.ramp_binary.empty() ? default_ramp_binary() : o.ramp_binary;
  h.out_dir = o.out.empty() ? "/tmp/ramp-hil-" + std::to_string(getpid()) : o.out;
  h.out_dir = std::filesystem::absolute(h.out_dir).string();
  std::filesystem::create_directories(h.out_dir);
  if (o.frames) h.frames_dir = h.out_dir + "/hil/frames";
  if (o.record) {
    h.record_dir = h.out_dir + "/hil";
    std::filesystem::create_directories(h.record_dir);
  }
  h.progress = true;
  // Both processes on the loopback configuration, never Cyclone's default;
  // a target's own configuration where given.
  const char* env_uri = std::getenv("CYCLONEDDS_URI");
  h.cyclone_uri = !o.target_dds.empty()
                      ? "file://" + std::filesystem::absolute(o.target_dds).string()
                  : env_uri != nullptr && *env_uri != '\0'
                      ? env_uri
                      : "file://" + repo_root() + "/config/cyclonedds-loopback.xml";
  setenv("CYCLONEDDS_URI", h.cyclone_uri.c_str(), 1);
  h.target = {.lidar_address = o.target_lidar_address,
              .lidar_port = o.target_lidar_port,
              .can_interface = o.target_can,
              .can_socket = o.target_can_socket};
  if (o.physics_priority) h.physics.fifo_priority = *o.physics_priority;
  if (o.physics_cpu) h.physics.cpu = *o.physics_cpu;
  h.limits = {.max_p99_ms = o.max_p99_late_ms, .max_late_ms = o.max_late_ms};

  const Scenario s = load_scenario_file(o.scenario);
  const app::Settings robot = load_robot(o, s);
  const std::string label = o.pipelines.empty() ? "ramp" : o.pipelines.front();
  const double scale = o.alpha_scale > 0 ? o.alpha_scale : default_alpha_scale(robot);
  app::Settings robot_rt = robot;
  robot_rt.runtime.rt_mode = o.ramp_rt;
  app::Settings settings = hil_target_settings(pipeline_settings(robot_rt, label, scale), s, o.seed,
                                               h.out_dir, h.target);
  // The animation draws the robot's rollouts: it publishes them (off by
  // default) at the frame rate, 2 Hz.
  if (!h.frames_dir.empty() && settings.dds.rollouts_rate_hz == 0.0) {
    settings.dds.rollouts_rate_hz = 2.0;
  }

  if (h.target.remote()) {
    std::printf(
        "waiting %.0f s for the robot at %s: start `ramp run --config %s/ramp.yaml` there "
        "(CYCLONEDDS_URI: %s)\n",
        h.ready_timeout_s, h.target.lidar_address.c_str(), h.out_dir.c_str(),
        h.cyclone_uri.c_str());
    std::fflush(stdout);
  }
  const HilResult hil = run_hil(s, settings, o.seed, label, repo_root(), h);
  std::printf("HIL %s\n%s", trial_line(hil.trial).c_str(), hil_report(hil).c_str());
  write_result(h.out_dir + "/hil", hil.trial);
  if (o.sil) {
    // The same settings in lockstep: sil_settings() inside run_trial gives
    // the robot the same sensor, source allowlist and seed.
    const TrialResult sil = run_trial(s, settings, o.seed, label, repo_root());
    std::printf("SIL %s\n", trial_line(sil).c_str());
    write_result(h.out_dir + "/sil", sil);
    const std::string table = comparison_table(sil, hil.trial);
    std::printf("\n%s", table.c_str());
    std::ofstream(h.out_dir + "/comparison.md") << table << "\n" << hil_report(hil);
  }
  std::printf("written: %s\n", h.out_dir.c_str());
  return hil.ready ? 0 : 1;
}

}  // namespace ramp::sim
