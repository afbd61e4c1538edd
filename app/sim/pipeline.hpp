// The experiment's pipeline labels: p1, p2, p3 and ramp as in Table I, and
// rampNN, RAMP with the paper's alpha = NN. p1-p3 are the paper's baselines,
// default MPPI (core::apply_paper_baseline); p1-ours .. p3-ours keep this
// project's stop constraint and corner circles from the robot config, so both
// comparisons can be made in one run. Configuration time.
#pragma once

#include <string>

#include "app/config/settings.hpp"

namespace ramp::sim {

// The robot settings with the label's Table I preset applied. rampNN sets
// alpha = NN * alpha_scale: equation (1) as printed needs a much larger
// alpha than the paper's numbers (docs/planner.md "Scales"), so the default
// scale maps the paper's 60 onto the robot config's alpha; 1 is the literal
// reading. Throws app::ConfigError naming the label and what is allowed.
app::Settings pipeline_settings(const app::Settings& robot, const std::string& label,
                                double alpha_scale);
// The default scale: robot alpha / 60.
[[nodiscard]] double default_alpha_scale(const app::Settings& robot) noexcept;

}  // namespace ramp::sim
