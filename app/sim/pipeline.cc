#include "app/sim/pipeline.hpp"

#include <cstdlib>
#include <string_view>

#include "ramp/core/pipeline_preset.hpp"

namespace ramp::sim {

double default_alpha_scale(const app::Settings& robot) noexcept {
  return robot.planner.alpha / 60.0;
}

app::Settings pipeline_settings(const app::Settings& robot, const std::string& label,
                                double alpha_scale) {
  app::Settings s = robot;
  std::string base = label;
  // pN-ours: the baseline with this project's stop constraint and corner
  // circles (the robot config's planner); pN: the paper's default MPPI.
  constexpr std::string_view kOurs = "-ours";
  const bool ours = base.size() > kOurs.size() && base.ends_with(kOurs) && base[0] == 'p';
  if (ours) base.resize(base.size() - kOurs.size());
  double paper_alpha = -1.0;
  if (label.size() > 4 && label.rfind("ramp", 0) == 0) {
    char* end = nullptr;
    paper_alpha = std::strtod(label.c_str() + 4, &end);
    if (end == nullptr || *end != '\0' || paper_alpha < 0.0) paper_alpha = -2.0;
    base = "ramp";
  }
  bool found = false;
  for (const auto& [name, value] : core::kPipelineNames) {
    if (name == base && paper_alpha > -2.0) {
      s.planner.pipeline = value;
      found = true;
    }
  }
  if (!found) {
    throw app::ConfigError(
        {"--pipelines: found '" + label +
         "', allowed: p1, p2, p3 (the paper's default MPPI), p1-ours, p2-ours, p3-ours (with "
         "the robot config's stop constraint and corner circles), ramp or rampNN (RAMP with "
         "the paper's alpha NN)"});
  }
  core::apply_pipeline_preset(s.planner.pipeline, s.map, s.planner);
  if (!ours) core::apply_paper_baseline(s.planner);
  if (paper_alpha >= 0.0) s.planner.alpha = paper_alpha * alpha_scale;
  return s;
}

}  // namespace ramp::sim
