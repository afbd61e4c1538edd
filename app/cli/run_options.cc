#include "app/cli/run_options.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>

#include "app/dds/dds_node.hpp"
#include "ramp/rt/shutdown_signal.hpp"

namespace ramp::app {}  // namespace ramp::app
