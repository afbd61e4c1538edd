#include "app/cli/run_args.hpp"

#include "app/config/runtime_params.hpp"

namespace ramp::app {

void add_run_options(CLI::App& app, RunArgs& args) {
  app.add_option("--config", args.config_path, "the robot's configuration (YAML)")
      ->required()
      ->type_name("FILE");
  add_choice(
      app, "--rt", choice_names(kRtModeNames),
      [&args](std::size_t i) { args.rt_override = std::string(kRtModeNames[i].first); },
      "real-time set-up, overriding runtime.rt_mode: strict fails where best-effort warns");
  add_number(app, "--duration-s", args.duration_s, kNonNegative,
             "stop after this many seconds (0: at Ctrl-C / SIGTERM)")
      ->type_name("S");
  add_number(app, "--status-period-s", args.status_period_s, kNonNegative,
             "seconds between status lines on stderr (0: none)")
      ->type_name("S");
  add_number_list(
      app, "--goal",
      [&args](const std::vector<double>& v) {
        args.stack.goal = Goal{v[0], v[1]};
      },
      {"X", "Y"}, "goal point in the odometry frame (m)");
  add_number_list(
      app, "--static-pose",
      [&args](const std::vector<double>& v) {
        args.stack.static_pose = PlanarPose{v[0], v[1], v[2]};
      },
      {"X", "Y", "YAW"}, "a fixed pose (m, m, rad) until odometry arrives");
  app.add_option("--record", args.record_path,
                 "record every output topic and the accepted inputs to this MCAP file "
                 "(overrides record.path; needs dds.enabled)")
      ->type_name("FILE.mcap");
}

}  // namespace ramp::app
