// The check of dds.security at configuration time: all six files or none,
// each one a readable file. Problems in the loader's form ("key: found 'X',
// allowed: ...").
#pragma once

#include <string>
#include <vector>

#include "app/config/runtime_params.hpp"

namespace ramp::app {

void check_dds_security(const DdsParams& dds, std::vector<std::string>& problems);

}  // namespace ramp::app
