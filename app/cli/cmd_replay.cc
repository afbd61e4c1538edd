// `ramp replay`: the whole binary on a recording. The pcap takes the place of
// the LiDAR's UDP stream (same driver, same threads); the robot is parked at
// --static-pose (default the origin) unless odometry arrives.
#include <cstdio>
#include <optional>
#include <string>

#include "app/cli/commands.hpp"
#include "app/cli/run_args.hpp"
#include "app/cli/run_options.hpp"
#include "app/config/settings.hpp"
#include "ramp/hal/lidar/lidar_params.hpp"

namespace ramp::app {
namespace {

struct ReplayArgs {
  std::string pcap, sensor, calib, metadata;
  std::optional<double> rate;  // unset: lidar.replay_rate of the config
};

void add_replay_options(CLI::App& app, ReplayArgs& r) {
  app.add_option("--pcap", r.pcap, "the LiDAR recording, in place of the UDP stream")
      ->required()
      ->type_name("FILE");
  add_choice(
      app, "--sensor", choice_names(hal::kLidarModelNames),
      [&r](std::size_t i) { r.sensor = std::string(hal::kLidarModelNames[i].first); },
      "the recorded sensor's model (default: lidar.model of the config)");
  app.add_option("--calib", r.calib, "Velodyne calibration file (lidar.calibration_file)")
      ->type_name("FILE");
  app.add_option("--metadata", r.metadata, "Ouster metadata JSON (lidar.metadata_file)")
      ->type_name("FILE");
  add_number(app, "--rate", r.rate, kNonNegative,
             "replay speed, 1: as recorded, 0: as fast as possible (lidar.replay_rate)")
      ->type_name("R");
}

}  // namespace

int cmd_replay(int argc, char** argv) {
  RunArgs args;
  ReplayArgs replay;
  args.stack.use_can = false;  // a recording has no drives; --can to talk to a bench anyway
  CLI::App app(
      "The whole stack on a LiDAR recording: the pcap takes the place of the LiDAR's "
      "UDP stream (same driver, same threads); the robot is parked at --static-pose "
      "(default the origin) unless odometry arrives.",
      "ramp replay");
  setup_command(app);
  add_run_options(app, args);
  add_replay_options(app, replay);
  app.add_flag("--loop", args.stack.loop_recording,
               "start the recording again at its end, until --duration-s or a signal (benches, "
               "drills)");
  app.add_flag("--can,!--no-can", args.stack.use_can,
               "send the wheel commands on CAN (a bench); default: computed and counted only");
  if (const auto rc = parse_command_line(app, argc, argv)) return *rc;
  if (!args.stack.static_pose) args.stack.static_pose = PlanarPose{};
  // The command line overrides the file, through the same validation.
  std::string overrides = "lidar:\n  source: pcap\n  pcap_file: \"" + replay.pcap + "\"\n";
  if (!replay.sensor.empty()) overrides += "  model: " + replay.sensor + "\n";
  if (!replay.calib.empty()) overrides += "  calibration_file: \"" + replay.calib + "\"\n";
  if (!replay.metadata.empty()) overrides += "  metadata_file: \"" + replay.metadata + "\"\n";
  if (replay.rate) overrides += "  replay_rate: " + std::to_string(*replay.rate) + "\n";
  auto settings = load_for_run(args);
  if (!settings) return 1;
  try {
    const Settings o = load_settings_text(overrides, "command line");
    settings->lidar.source = o.lidar.source;
    settings->lidar.pcap_file = o.lidar.pcap_file;
    if (!replay.sensor.empty()) settings->lidar.model = o.lidar.model;
    if (!replay.calib.empty()) settings->lidar.calibration_file = o.lidar.calibration_file;
    if (!replay.metadata.empty()) settings->lidar.metadata_file = o.lidar.metadata_file;
    if (replay.rate) settings->lidar.replay_rate = o.lidar.replay_rate;
    // The allowlist guards a live network; a recording carries the recording
    // robot's sensor addresses, which the config of this machine need not know.
    settings->lidar.allowed_sources.clear();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return run_stack(*settings, args);
}

}  // namespace ramp::app
