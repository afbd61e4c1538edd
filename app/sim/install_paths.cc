#include "app/sim/install_paths.hpp"

#include <filesystem>
#include <system_error>

namespace ramp::sim {
namespace fs = std::filesystem;

namespace {

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// `installed` where it exists, else the path the build compiled in.
std::string installed_or(const fs::path& installed, const char* built) {
  std::error_code ec;
  return !installed.empty() && fs::exists(installed, ec) ? installed.string() : built;
}

}  // namespace

std::string default_ramp_binary() {
  const fs::path dir = executable_dir();
  return installed_or(dir.empty() ? dir : dir / "ramp", RAMP_SIM_RAMP_BINARY);
}

std::string figures_script() {
  const std::string data = installed_data_dir();
  return installed_or(data.empty() ? fs::path() : fs::path(data) / "figures.py",
                      RAMP_SIM_FIGURES_SCRIPT);
}

std::string installed_data_dir() {
  const fs::path dir = executable_dir();
  return dir.empty() ? std::string() : (dir.parent_path() / "share/ramp-sim").string();
}

}  // namespace ramp::sim
