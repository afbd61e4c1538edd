// Where ramp-sim finds the programs it runs and the files it reads, in the
// build tree (build/bin/ramp-sim beside build/bin/ramp, the sources' scripts)
// and as the ramp-sim package installs them (/usr/bin/ramp-sim beside
// /usr/bin/ramp, scripts and scenarios in /usr/share/ramp-sim).
#pragma once

#include <string>

namespace ramp::sim {

// The ramp beside this ramp-sim, else the one this build made.
std::string default_ramp_binary();
// The figures script of the installed package, else the source tree's.
std::string figures_script();
// <dir of this executable>/../share/ramp-sim: the package's config/ and
// scripts ("" where this executable's path is unknown).
std::string installed_data_dir();

}  // namespace ramp::sim
