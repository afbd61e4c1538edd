// Applies the pipeline preset (Table I of the paper) after loading: the
// pipeline decides the mapping method, so map.method is not a key of its own.
#include "app/config/settings.hpp"

namespace ramp::app {

void apply_presets(Settings& s) {
  switch (s.planner.pipeline) {
    case core::Pipeline::kP1:
    case core::Pipeline::kP2:
      s.map.method = core::MapMethod::kRaytrace;
      break;
    case core::Pipeline::kP3:
    case core::Pipeline::kRamp:
      s.map.method = core::MapMethod::kInflation;
      break;
  }
}

}  // namespace ramp::app
