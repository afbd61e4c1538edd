// `ramp replay`: the whole binary on a recording. The pcap takes the place of
// the LiDAR's UDP stream (same driver, same threads); the robot is parked at
// --static-pose (default the origin) unless odometry arrives.
#include <cstdio>
#include <string>

#include "app/cli/commands.hpp"
#include "app/cli/run_options.hpp"

namespace ramp::app {

bool parse_run_args(int argc, char** argv, RunArgs& args,
                    bool (*extra)(const std::string&, const char*, void*), void* ctx);
std::optional<Settings> load_for_run(const RunArgs& args);

namespace {

struct ReplayArgs {
  std::string pcap, sensor, calib, metadata;
  double rate = 1.0;
  bool rate_set = false;
};

bool parse_replay_arg(const std::string& a, const char* v, void* ctx) {
  auto& r = *static_cast<ReplayArgs*>(ctx);
  if (a == "--pcap") {
    r.pcap = v;
  } else if (a == "--sensor") {
    r.sensor = v;
  } else if (a == "--calib") {
    r.calib = v;
  } else if (a == "--metadata") {
    r.metadata = v;
  } else if (a == "--rate") {
    r.rate = std::atof(v);
    r.rate_set = true;
  } else {
    return false;
  }
  return true;
}

int usage() {
  std::fprintf(stderr,
               "usage: ramp replay --config FILE --pcap FILE [--sensor vlp16|vlp32c|hdl32e|ouster]\n"
               "                   [--calib FILE | --metadata FILE] [--rate R (0: as fast as "
               "possible)]\n"
               "                   [--goal X,Y] [--static-pose X,Y,YAW] [--can] [--duration-s S]\n");
  return 2;
}

}  // namespace

int cmd_replay(int argc, char** argv) {
  RunArgs args;
  ReplayArgs replay;
  args.stack.use_can = false;  // a recording has no drives; --can to talk to a bench anyway
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]) == "--can") {
      args.stack.use_can = true;
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (!parse_run_args(static_cast<int>(rest.size()), rest.data(), args, parse_replay_arg,
                      &replay) ||
      replay.pcap.empty()) {
    return usage();
  }
  if (!args.stack.static_pose) args.stack.static_pose = PlanarPose{};
  // The command line overrides the file, through the same validation.
  std::string overrides = "lidar:\n  source: pcap\n  pcap_file: \"" + replay.pcap + "\"\n";
  if (!replay.sensor.empty()) overrides += "  model: " + replay.sensor + "\n";
  if (!replay.calib.empty()) overrides += "  calibration_file: \"" + replay.calib + "\"\n";
  if (!replay.metadata.empty()) overrides += "  metadata_file: \"" + replay.metadata + "\"\n";
  if (replay.rate_set) overrides += "  replay_rate: " + std::to_string(replay.rate) + "\n";
  auto settings = load_for_run(args);
  if (!settings) return 1;
  try {
    const Settings o = load_settings_text(overrides, "command line");
    settings->lidar.source = o.lidar.source;
    settings->lidar.pcap_file = o.lidar.pcap_file;
    if (!replay.sensor.empty()) settings->lidar.model = o.lidar.model;
    if (!replay.calib.empty()) settings->lidar.calibration_file = o.lidar.calibration_file;
    if (!replay.metadata.empty()) settings->lidar.metadata_file = o.lidar.metadata_file;
    if (replay.rate_set) settings->lidar.replay_rate = o.lidar.replay_rate;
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
