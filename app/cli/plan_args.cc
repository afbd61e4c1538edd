#include "app/cli/plan_args.hpp"

namespace ramp::app {

void add_plan_options(CLI::App& app, PlanArgs& a) {
  app.add_option("--map", a.map_dir, "a map directory (map.yaml, map.pgm, slope.npy)")
      ->required()
      ->type_name("DIR");
  add_number_list(app, "--start", a.start, {"X", "Y", "YAW"},
                  "start pose in the map frame (m, m, rad)")
      ->required();
  add_number_list(app, "--goal", a.goal, {"X", "Y"}, "goal point in the map frame (m)")->required();
  app.add_option("--out", a.out_csv, "trajectory CSV: t,x,y,yaw,v,omega,v_left,v_right,cell,slope")
      ->required()
      ->type_name("PLAN.csv");
  app.add_option("--png", a.out_png, "picture of the plan (default: PLAN.png next to the CSV)")
      ->type_name("FILE");
  app.add_option("--config", a.config, "configuration (default: the built-in defaults)")
      ->type_name("FILE");
  add_choice(app, "--pipeline", a.pipeline, core::kPipelineNames,
             "Table I preset (map method, cost, unknown space, risk constraints) in place of the "
             "config's planner.pipeline; keys the config sets explicitly still win");
  add_choice(app, "--reading", a.reading, core::kCostReadingNames,
             "reading of equation (1), docs/planner.md (default: planner.reading)");
  add_number(app, "--alpha", a.alpha, kNonNegative,
             "weight of the unknown-space speed term (default: planner.alpha)")
      ->type_name("A");
  add_number(app, "--speed", a.speed_mps, kAnyNumber, "initial speed on both wheels (m/s)");
  add_integer(app, "--iterations", a.iterations, 1, 100000, "MPPI iterations");
  add_integer(app, "--samples", a.samples, 16, 65536,
              "rollouts per iteration (default: planner.samples)")
      ->type_name("K");
  add_integer(app, "--threads", a.threads, 1, 64, "planner threads (default: planner.threads)")
      ->type_name("T");
  add_integer(app, "--seed", a.seed, 0, 2147483647LL, "noise seed (default: planner.seed)")
      ->type_name("S");
}

Settings plan_settings(const PlanArgs& a) {
  Settings s =
      a.config.empty() ? default_settings(a.pipeline) : load_settings_file(a.config, a.pipeline);
  if (a.reading) s.planner.reading = *a.reading;
  if (a.alpha) s.planner.alpha = *a.alpha;
  if (a.seed) s.planner.seed = *a.seed;
  if (a.samples) s.planner.samples = *a.samples;
  if (a.threads) s.planner.threads = *a.threads;
  s.planner.iterations = a.iterations;
  return s;
}

}  // namespace ramp::app
