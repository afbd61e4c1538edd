#include "app/config/dds_security_check.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

namespace ramp::app {
namespace {

// Why a path cannot be read as a file ("" when it can).
std::string unreadable(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::strerror(errno);
  char c = 0;
  in.get(c);
  if (in.bad() || (in.fail() && !in.eof())) return "not a readable file";
  return "";
}

}  // namespace

void check_dds_security(const DdsParams& dds, std::vector<std::string>& problems) {
  if (!dds.security.configured()) return;
  for (const DdsSecurityParams::File& f : DdsSecurityParams::kFiles) {
    const std::string key = "dds.security." + std::string(f.key);
    const std::string& path = dds.security.*f.path;
    if (path.empty()) {
      problems.push_back(key +
                         ": found '', allowed: a readable file (the six dds.security files are "
                         "given together, or none)");
      continue;
    }
    const std::string why = unreadable(path);
    if (!why.empty()) {
      problems.push_back(key + ": found '" + path + "', allowed: a readable file (" + why + ")");
    }
  }
}

}  // namespace ramp::app
