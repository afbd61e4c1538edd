// `ramp plan`: one offline planning problem on a saved map. Runs the same
// planner as the robot, for --iterations MPPI iterations from a standing
// start, and writes the chosen trajectory as CSV and PNG.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "app/cli/commands.hpp"
#include "app/cli/plan_args.hpp"
#include "app/config/settings.hpp"
#include "app/io/map_reader.hpp"
#include "app/io/plan_writer.hpp"
#include "ramp/core/plan/planner.hpp"

namespace ramp::app {

int cmd_plan(int argc, char** argv) {
  PlanArgs a;
  CLI::App app(
      "One offline planning problem on a saved map: the same planner as the robot, for "
      "--iterations MPPI iterations from a standing start (or --speed on both wheels); writes "
      "the chosen trajectory as CSV and PNG. Exit 0: a feasible plan; 1: no feasible plan (a "
      "controlled stop is written) or an error; 2: usage.",
      "ramp plan");
  setup_command(app);
  add_plan_options(app, a);
  if (const auto rc = parse_command_line(app, argc, argv)) return *rc;
  if (a.out_png.empty()) {
    a.out_png = std::filesystem::path(a.out_csv).replace_extension(".png").string();
  }

  try {
    const Settings s = plan_settings(a);
    MapDirInfo info;
    const core::TerrainMap map = read_map_dir(a.map_dir, &info);
    core::Planner planner(s.planner, s.vehicle, s.risk);
    const core::VehicleState start{a.start[0], a.start[1], a.start[2], a.speed_mps, a.speed_mps};
    const core::GoalPoint goal{a.goal[0], a.goal[1]};
    const auto t0 = std::chrono::steady_clock::now();
    const core::PlanStatus status = planner.plan(map, start, goal);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const core::Trajectory& tr = planner.trajectory();
    write_plan_csv(a.out_csv, tr);
    write_plan_png(a.out_png, map, tr, goal, s.planner.goal_radius_m,
                   s.vehicle.max_wheel_speed_mps);

    double sum_v = 0.0;
    for (const auto& p : tr.points) sum_v += std::abs(p.v_mps);
    const char* status_name = status == core::PlanStatus::kOk ? "ok"
                              : status == core::PlanStatus::kAllInfeasible
                                  ? "all rollouts infeasible: controlled stop"
                                  : "bad input: controlled stop";
    std::printf(
        "pipeline %s (cost %s, unknown space %s, risk constraints %s, reading %s, alpha %g), "
        "%d samples x %d steps x %d iterations on %d threads: %.1f ms\n"
        "status: %s; cost %.1f; goal %s (TTR %.2f s); mean speed %.2f m/s; "
        "%d feasible samples\nwrote %s and %s%s\n",
        std::string(core::choice_name(core::kPipelineNames, s.planner.pipeline)).c_str(),
        std::string(core::choice_name(core::kCostKindNames, s.planner.cost)).c_str(),
        std::string(core::choice_name(core::kUnknownSpaceNames, s.planner.unknown_space)).c_str(),
        s.planner.risk_constraints ? "on" : "off",
        std::string(core::choice_name(core::kCostReadingNames, s.planner.reading)).c_str(),
        s.planner.alpha, planner.samples(), planner.steps(), s.planner.iterations,
        s.planner.threads, ms, status_name, tr.cost, tr.reaches_goal ? "reached" : "not reached",
        tr.time_to_reach_s, sum_v / static_cast<double>(tr.points.size()), tr.feasible_samples,
        a.out_csv.c_str(), a.out_png.c_str(),
        info.has_slope ? "" : " (no slope layer: flat terrain assumed)");
    return status == core::PlanStatus::kOk ? 0 : 1;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "ramp plan: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ramp plan: %s\n", e.what());
    return 1;
  }
}

}  // namespace ramp::app
