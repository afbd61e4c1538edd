// The body of `ramp run` and `ramp replay` once their arguments are parsed:
// build the stack, start DDS and the threads, run until shutdown, stop, print
// the final report. The exit status says what happened (exit_code.hpp).
#include <cstdio>
#include <memory>

#include "app/cli/run_options.hpp"
#include "app/dds/dds_node.hpp"
#include "app/dds/tf_mount.hpp"
#include "app/runtime/exit_code.hpp"
#include "ramp/rt/shutdown_signal.hpp"

namespace ramp::app {
namespace {

// One line after the final report: what the recording holds, what it lost.
void print_recording(const Settings& settings, dds::DdsNode& node) {
  const record::RecordCounters& r = node.record_counters();
  std::fprintf(stderr,
               "ramp: recorded %llu messages (%.1f MB) in %llu file(s) to %s; %llu not recorded, "
               "%llu file(s) not opened\n",
               static_cast<unsigned long long>(r.messages.load()),
               static_cast<double>(r.bytes.load()) * 1e-6,
               static_cast<unsigned long long>(r.files.load()), settings.record.path.c_str(),
               static_cast<unsigned long long>(r.write_failures + r.inputs_dropped),
               static_cast<unsigned long long>(r.open_failures.load()));
}

}  // namespace

int run_stack(const Settings& settings, const RunArgs& args) {
  rt::install_shutdown_handlers();
  std::unique_ptr<Stack> stack;
  std::unique_ptr<dds::DdsNode> node;
  try {
    StackOptions options = args.stack;
    options.telemetry = settings.dds.enabled;
    // Before the stack: the mapper is built with the mount.
    const dds::LidarMount mount = dds::lidar_mount(settings);
    options.lidar_mount = mount.source;
    Settings mounted = settings;
    mounted.lidar.extrinsics = mount.extrinsics;
    if (settings.tf.lidar_mount_from_tf)
      std::fprintf(stderr, "ramp: lidar mount from %s\n", mount.source.c_str());
    stack = std::make_unique<Stack>(mounted, options);
    // DDS threads start first (odometry may arrive as soon as the stack runs)
    // and stop last; the control threads never call DDS.
    if (settings.dds.enabled) {
      node = std::make_unique<dds::DdsNode>(*stack);
      node->start();
    }
    stack->start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ramp: start-up failed: %s\n", e.what());
    return kExitStartupFailure;
  }
  std::fprintf(
      stderr, "ramp: running (platform %s, pipeline %s); Ctrl-C stops\n",
      std::string(core::choice_name(kPlatformNames, settings.platform)).c_str(),
      std::string(core::choice_name(core::kPipelineNames, settings.planner.pipeline)).c_str());
  int rc = kExitOk;
  try {
    rc = stack->run_until_shutdown(args.duration_s, args.status_period_s);
  } catch (const std::exception& e) {  // --rt strict: a TBB worker refused its set-up
    std::fprintf(stderr, "ramp: %s\n", e.what());
    rc = kExitStartupFailure;
  }
  stack->stop();
  if (node) node->stop();
  std::printf("%s", stack->final_report().c_str());
  // The report whole before the lines on stderr: in a journal or a log that
  // takes both, a buffered report would otherwise be cut by them mid-line.
  std::fflush(stdout);
  if (node && !settings.record.path.empty()) print_recording(settings, *node);
  if (rc == kExitOk) {
    std::fprintf(stderr, "ramp: stopped cleanly\n");
  } else {
    std::fprintf(stderr, "ramp: stopped: %s (exit status %d)\n",
                 stack->failure().empty() ? "real-time set-up refused" : stack->failure().c_str(),
                 rc);
  }
  return rc;
}

}  // namespace ramp::app
