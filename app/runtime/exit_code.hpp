// What `ramp run` / `ramp replay` exit with (README "Exit status"); systemd's
// Restart=on-failure restarts on every non-zero one.
#pragma once

namespace ramp::app {

enum ExitCode : int {
  kExitOk = 0,              // SIGINT / SIGTERM, --duration-s, or the end of a replay
  kExitStartupFailure = 1,  // bad configuration, real-time set-up refused (--rt strict), ...
  kExitUsage = 2,           // bad command line
  kExitLidarError = 3,      // the LiDAR source failed while running (not end of file)
  kExitCanFailure = 4,      // a drive fault the reset policy leaves standing
};

}  // namespace ramp::app
