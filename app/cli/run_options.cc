#include "app/cli/run_options.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>

#include "app/dds/dds_node.hpp"
#include "ramp/rt/shutdown_signal.hpp"

namespace ramp::app {

int run_stack(const Settings& settings, const RunArgs& args) {
  rt::install_shutdown_handlers();
  try {
    StackOptions options = args.stack;
    options.telemetry = settings.dds.enabled;
    Stack stack(settings, options);
    // DDS threads start first (odometry may arrive as soon as the stack runs)
    // and stop last; the control threads never call DDS.
    std::unique_ptr<dds::DdsNode> node;
    if (settings.dds.enabled) {
      node = std::make_unique<dds::DdsNode>(stack);
      node->start();
    }
    stack.start();
    std::fprintf(
        stderr, "ramp: running (platform %s, pipeline %s); Ctrl-C stops\n",
        settings.platform.c_str(),
        std::string(core::choice_name(core::kPipelineNames, settings.planner.pipeline)).c_str());
    const int rc = stack.run_until_shutdown(args.duration_s, args.status_period_s);
    stack.stop();
    if (node) node->stop();
    std::printf("%s", stack.final_report().c_str());
    std::fprintf(stderr, "ramp: stopped cleanly\n");
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ramp: start-up failed: %s\n", e.what());
    return 1;
  }
}

}  // namespace ramp::app
