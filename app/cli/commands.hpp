// The subcommands of the `ramp` binary. Each lives in its own app/cli/*.cc and
// takes the arguments after its name (argv[0] is the subcommand).
#pragma once

namespace ramp::app {

// Returns the process exit status: 0 ok, 1 failure, 2 usage error.
int cmd_check_config(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_decode(int argc, char** argv);
int cmd_plan(int argc, char** argv);
int cmd_replay(int argc, char** argv);
int cmd_map(int argc, char** argv);
int cmd_top(int argc, char** argv);
int cmd_recorder(int argc, char** argv);
// commands: declare new ones above this line

}  // namespace ramp::app
