#include "app/dds/status_report.hpp"

#include <cmath>
#include <cstdio>

#include "app/dds/ros_convert.hpp"
#include "ramp/rt/counter_schema.hpp"

namespace ramp::app::dds {
namespace {

template <class T>
void point_seq(T& seq, auto* buffer, std::size_t n) {
  seq._buffer = buffer;
  seq._length = static_cast<std::uint32_t>(n);
  seq._maximum = static_cast<std::uint32_t>(n);
  seq._release = false;
}

char* c_str(std::string& s) { return s.data(); }

// The stages as Stack::visit_timings describes them.
struct StageCollector {
  struct Stage {
    const char* name;
    const rt::LatencyHistogram* h;
    std::int64_t last_ns;
  };
  std::vector<Stage> out;
  void timing(const char* name, const rt::LatencyHistogram& h, std::int64_t last_ns,
              const char* /*meaning*/) {
    out.push_back({name, &h, last_ns});
  }
};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.6g", v);
  return b;
}

}  // namespace

std::vector<CounterEntry> collect_counters(const Stack& stack, const TelemetryCounters& t) {
  std::vector<CounterEntry> out;
  const auto collect = [&out](const rt::CounterInfo& c) {
    out.push_back({c.name, c.unit, c.value});
  };
  rt::for_each_counter(stack, collect);
  rt::for_each_counter(t, collect, "dds");
  return out;
}

std::uint8_t health_of(DriveState s, double left_mps, double right_mps) noexcept {
  if (s == DriveState::kDriving) return 0;
  const bool moving = std::abs(left_mps) > 1e-3 || std::abs(right_mps) > 1e-3;
  return moving ? 2 : 3;
}

void StatusReport::build_status(const Stack& stack, const TelemetryCounters& t,
                                const ControlSnapshot& snap,
                                builtin_interfaces_msg_dds__Time_ stamp,
                                ramp_msgs_msg_dds__Status_& msg) {
  const Settings& cfg = stack.settings();
  frame_ = cfg.dds.odom_frame_id;
  msg.header.stamp = stamp;
  msg.header.frame_id = c_str(frame_);
  msg.health = health_of(snap.state, snap.left_mps, snap.right_mps);
  // A driving robot whose map input is being clamped or dropped is degraded.
  if (msg.health == 0 && stack.mapper_counters().slices_clock_mismatch.load() > 0) msg.health = 1;
  msg.state_code = static_cast<std::uint8_t>(snap.state);
  state_ = drive_state_name(snap.state);
  msg.state = c_str(state_);
  const GoalVerdict gv = stack.input_counters().last_goal_verdict.load();
  rejection_ = gv == GoalVerdict::kAccepted ? "" : goal_verdict_name(gv);
  msg.goal_rejection = c_str(rejection_);
  msg.goal_active = snap.goal_active;
  msg.goal_x_m = snap.goal_x_m;
  msg.goal_y_m = snap.goal_y_m;
  msg.x_m = snap.x_m;
  msg.y_m = snap.y_m;
  msg.yaw_rad = snap.yaw_rad;
  msg.left_mps = snap.left_mps;
  msg.right_mps = snap.right_mps;
  msg.lidar_stamp_s = stack.last_scan_stamp_s();
  // The stamp of the sample x / y / yaw come from (the input's newest sample
  // may already be one later).
  msg.odom_stamp_s = snap.odom_stamp_s;
  const auto& cs = stack.control_cycle_stats();
  msg.cycles = cs.cycles.load();
  msg.overruns = cs.overruns.load();
  pipeline_ = std::string(core::choice_name(core::kPipelineNames, cfg.planner.pipeline));
  msg.pipeline = c_str(pipeline_);

  StageCollector stages;
  stack.visit_timings(stages);
  stage_names_.assign(stages.out.size(), {});
  stages_.assign(stages.out.size(), {});
  for (std::size_t i = 0; i < stages.out.size(); ++i) {
    const auto& st = stages.out[i];
    stage_names_[i] = st.name;
    stages_[i] = {c_str(stage_names_[i]),
                  st.last_ns >= 0 ? static_cast<double>(st.last_ns) * 1e-6 : NAN,
                  static_cast<double>(st.h->percentile_ns(0.5)) * 1e-6,
                  static_cast<double>(st.h->percentile_ns(0.99)) * 1e-6,
                  static_cast<double>(st.h->max_ns()) * 1e-6,
                  st.h->count()};
  }
  point_seq(msg.stages, stages_.data(), stages_.size());

  counters_ = collect_counters(stack, t);
  counter_msgs_.resize(counters_.size());
  for (std::size_t i = 0; i < counters_.size(); ++i) {
    counter_msgs_[i] = {c_str(counters_[i].name), c_str(counters_[i].unit), counters_[i].value};
  }
  point_seq(msg.counters, counter_msgs_.data(), counter_msgs_.size());

  params_ = {{"platform", std::string(core::choice_name(kPlatformNames, cfg.platform))},
             {"pipeline", pipeline_},
             {"planner.rate_hz", num(cfg.planner.rate_hz)},
             {"planner.horizon_s", num(cfg.planner.horizon_s)},
             {"planner.samples", num(cfg.planner.samples)},
             {"map.size_m", num(cfg.map.size_m)},
             {"map.resolution_m", num(cfg.map.resolution_m)},
             {"watchdog.pose_timeout_s", num(cfg.watchdog.pose_timeout_s)},
             {"watchdog.stop_decel_mps2", num(cfg.watchdog.stop_decel_mps2)},
             {"dds.goals_enabled", cfg.dds.goals_enabled ? "true" : "false"},
             {"lidar.mount", stack.options().lidar_mount},
             {"dds.security", security_}};
  param_msgs_.resize(params_.size());
  for (std::size_t i = 0; i < params_.size(); ++i) {
    param_msgs_[i] = {c_str(params_[i].first), c_str(params_[i].second)};
  }
  point_seq(msg.parameters, param_msgs_.data(), param_msgs_.size());
}

void StatusReport::build_diagnostics(const Stack& stack, const TelemetryCounters& t,
                                     const ControlSnapshot& snap,
                                     builtin_interfaces_msg_dds__Time_ stamp,
                                     diagnostic_msgs_msg_dds__DiagnosticArray_& msg) {
  constexpr std::uint8_t kOk = 0, kWarn = 1, kError = 2;
  if (counters_.empty()) counters_ = collect_counters(stack, t);
  const auto component_of = [](const std::string& n) { return n.substr(0, n.find('.')); };
  const DriveState s = snap.state;
  components_.clear();
  const auto add = [&](const char* name, std::uint8_t level, std::string message) {
    Component c{level, std::string("ramp: ") + name, std::move(message), {}};
    for (const auto& e : counters_) {
      if (component_of(e.name) == name) c.values.emplace_back(e.name, std::to_string(e.value));
    }
    components_.push_back(std::move(c));
  };
  add("control",
      s == DriveState::kDriving || s == DriveState::kNoGoal || s == DriveState::kGoalReached ? kOk
      : is_fault_stop(s) ? kError
                         : kWarn,
      drive_state_name(s));
  add("lidar", s == DriveState::kNoLidar ? kError : kOk,
      s == DriveState::kNoLidar ? "stale" : "ok");
  components_.back().values.emplace_back("mount", stack.options().lidar_mount);
  add("mapper", s == DriveState::kClockMismatch || s == DriveState::kMapStale ? kError : kOk,
      s == DriveState::kClockMismatch ? "slices outside the odometry history"
      : s == DriveState::kMapStale    ? "stalled: no new map within watchdog.map_timeout_s"
                                      : "ok");
  add("odom", s == DriveState::kNoPose || s == DriveState::kOdomJump ? kError : kOk,
      s == DriveState::kNoPose     ? "stale or missing"
      : s == DriveState::kOdomJump ? "jumped: farther than the wheels allow"
                                   : "ok");
  const GoalVerdict gv = stack.input_counters().last_goal_verdict.load();
  add("goal", gv == GoalVerdict::kAccepted ? kOk : kWarn,
      gv == GoalVerdict::kAccepted ? (snap.goal_active ? "active" : "none")
                                   : std::string("rejected: ") + goal_verdict_name(gv));
  add("cycle", kOk, "");
  add("dds", t.write_failures.load() > 0 ? kWarn : kOk, "security " + security_);
  const hal::WheelCommandSink* w = stack.wheels();
  const bool can_bad =
      w != nullptr && (w->wheel_phase() == hal::WheelPhase::kFault ||
                       w->wheel_phase() == hal::WheelPhase::kRecovering || is_wheel_fault(s));
  add("can", can_bad ? kError : kOk, w == nullptr ? "disabled (no CAN)" : stack.wheel_text());

  component_values_.resize(components_.size());
  statuses_.resize(components_.size());
  for (std::size_t i = 0; i < components_.size(); ++i) {
    Component& c = components_[i];
    auto& kv = component_values_[i];
    kv.resize(c.values.size());
    for (std::size_t k = 0; k < c.values.size(); ++k) {
      kv[k] = {c_str(c.values[k].first), c_str(c.values[k].second)};
    }
    statuses_[i].level = c.level;
    statuses_[i].name = c_str(c.name);
    statuses_[i].message = c_str(c.message);
    statuses_[i].hardware_id = c_str(hardware_id_);
    point_seq(statuses_[i].values, kv.data(), kv.size());
  }
  frame_ = stack.settings().dds.odom_frame_id;
  msg.header.stamp = stamp;
  msg.header.frame_id = c_str(frame_);
  point_seq(msg.status, statuses_.data(), statuses_.size());
}

}  // namespace ramp::app::dds
