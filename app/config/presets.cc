// Applies the pipeline preset (Table I of the paper): the pipeline decides
// the mapping method, the cost, how unknown space counts and whether the risk
// constraints hold. Keys given explicitly in a file override the preset (the
// loader applies the preset first, then reads the file over it).
#include "app/config/settings.hpp"
#include "ramp/core/pipeline_preset.hpp"

namespace ramp::app {

void apply_presets(Settings& s) {
  core::apply_pipeline_preset(s.planner.pipeline, s.map, s.planner);
}

const std::vector<std::string>& preset_keys() {
  // core::apply_pipeline_preset's fields that are keys (planner.pipeline
  // itself is the file's choice).
  static const std::vector<std::string> keys{"planner.cost", "planner.unknown_space",
                                             "planner.risk_constraints"};
  return keys;
}

core::MapParams map_params(const Settings& s) {
  core::MapParams p = s.map;
  p.sensor_height_m = s.lidar.extrinsics.z_m;
  return p;
}

}  // namespace ramp::app
