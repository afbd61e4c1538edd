// `ramp plan`: one offline planning problem on a saved map. Runs the same
// planner as the robot, for --iterations MPPI iterations from a standing
// start, and writes the chosen trajectory as CSV and PNG.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>

#include "app/cli/arg_parse.hpp"
#include "app/cli/commands.hpp"
#include "app/config/settings.hpp"
#include "app/io/map_reader.hpp"
#include "app/io/plan_writer.hpp"
#include "ramp/core/plan/pipeline_preset.hpp"
#include "ramp/core/plan/planner.hpp"

namespace ramp::app {
namespace {

constexpr int kDefaultIterations = 50;  // an offline plan has time to converge from rest

constexpr const char* kUsage =
    "usage: ramp plan --map DIR --start X,Y,YAW --goal X,Y --out PLAN.csv\n"
    "                 [--pipeline p1|p2|p3|ramp] [--alpha A] [--reading R] [--iterations N]\n"
    "                 [--seed S]\n"
    "                 [--samples K] [--threads T] [--speed V] [--config FILE] [--png FILE]\n"
    "  Plans from a standing start (or --speed V m/s on both wheels) and writes the\n"
    "  trajectory as CSV (t,x,y,yaw,v,omega,v_left,v_right,cell,slope) and a PNG\n"
    "  (default: PLAN.png next to the CSV). --reading picks the reading of equation (1):\n"
    "  literal, literal_ttr, time_to_go, time_to_go_ttr or speed_squared (the default;\n"
    "  docs/planner.md). Exit 0: a feasible plan; 1: no feasible\n"
    "  plan (a controlled stop is written) or an error; 2: usage.\n";

bool parse_number(const char* text, double& out) { return parse_number_list(text, &out, 1); }

bool parse_int(const char* text, long lo, long hi, long& out) {
  char* end = nullptr;
  out = std::strtol(text, &end, 10);
  return end != text && *end == '\0' && out >= lo && out <= hi;
}

struct Args {
  std::string map_dir, out_csv, out_png, config, pipeline, reading;
  double start[3] = {};
  double goal[2] = {};
  bool has_start = false, has_goal = false;
  double alpha = NAN, speed = 0.0;
  long iterations = -1, samples = -1, threads = -1;
  long long seed = -1;
};

// The reading of equation (1) named `name`; false when there is none.
bool set_reading(const std::string& name, core::CostReading& out) {
  for (const auto& [choice, value] : core::kCostReadingNames) {
    if (name == choice) {
      out = value;
      return true;
    }
  }
  return false;
}

int usage_error(const char* why) {
  std::fprintf(stderr, "ramp plan: %s\n%s", why, kUsage);
  return 2;
}

}  // namespace

int cmd_plan(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::printf("%s", kUsage);
      return 0;
    }
    if (i + 1 >= argc) return usage_error(("missing value after " + std::string(flag)).c_str());
    const char* value = argv[++i];
    long n = 0;
    if (flag == "--map") {
      a.map_dir = value;
    } else if (flag == "--out") {
      a.out_csv = value;
    } else if (flag == "--png") {
      a.out_png = value;
    } else if (flag == "--config") {
      a.config = value;
    } else if (flag == "--pipeline") {
      a.pipeline = value;
    } else if (flag == "--reading") {
      a.reading = value;
    } else if (flag == "--start") {
      if (!parse_number_list(value, a.start, 3)) return usage_error("--start wants X,Y,YAW");
      a.has_start = true;
    } else if (flag == "--goal") {
      if (!parse_number_list(value, a.goal, 2)) return usage_error("--goal wants X,Y");
      a.has_goal = true;
    } else if (flag == "--alpha") {
      if (!parse_number(value, a.alpha) || a.alpha < 0.0)
        return usage_error("--alpha wants A >= 0");
    } else if (flag == "--speed") {
      if (!parse_number(value, a.speed)) return usage_error("--speed wants a number (m/s)");
    } else if (flag == "--iterations") {
      if (!parse_int(value, 1, 100000, a.iterations))
        return usage_error("--iterations wants 1..100000");
    } else if (flag == "--samples") {
      if (!parse_int(value, 16, 65536, a.samples)) return usage_error("--samples wants 16..65536");
    } else if (flag == "--threads") {
      if (!parse_int(value, 1, 64, a.threads)) return usage_error("--threads wants 1..64");
    } else if (flag == "--seed") {
      if (!parse_int(value, 0, 2147483647L, n)) return usage_error("--seed wants 0..2^31-1");
      a.seed = n;
    } else {
      return usage_error(("unknown option " + std::string(flag)).c_str());
    }
  }
  if (a.map_dir.empty() || a.out_csv.empty() || !a.has_start || !a.has_goal) {
    return usage_error("--map, --start, --goal and --out are required");
  }
  if (a.out_png.empty()) {
    a.out_png = std::filesystem::path(a.out_csv).replace_extension(".png").string();
  }

  try {
    Settings s = a.config.empty() ? default_settings() : load_settings_file(a.config);
    core::Pipeline pipeline = s.planner.pipeline;
    if (!a.pipeline.empty()) {
      bool known = false;
      for (const auto& [name, value] : core::kPipelineNames) {
        if (a.pipeline == name) {
          pipeline = value;
          known = true;
        }
      }
      if (!known) return usage_error("--pipeline wants p1, p2, p3 or ramp");
    }
    // The pipeline decides cost, unknown-space mode and risk constraints.
    core::apply_pipeline_preset(pipeline, s.map, s.planner);
    if (!a.reading.empty() && !set_reading(a.reading, s.planner.reading)) {
      return usage_error(
          "--reading wants literal, literal_ttr, time_to_go, time_to_go_ttr or speed_squared");
    }
    if (!std::isnan(a.alpha)) s.planner.alpha = a.alpha;
    if (a.seed >= 0) s.planner.seed = static_cast<std::uint64_t>(a.seed);
    if (a.samples > 0) s.planner.samples = static_cast<int>(a.samples);
    if (a.threads > 0) s.planner.threads = static_cast<int>(a.threads);
    s.planner.iterations = a.iterations > 0 ? static_cast<int>(a.iterations) : kDefaultIterations;

    MapDirInfo info;
    const core::TerrainMap map = read_map_dir(a.map_dir, &info);
    core::Planner planner(s.planner, s.vehicle, s.risk);
    const core::VehicleState start{a.start[0], a.start[1], a.start[2], a.speed, a.speed};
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
        "pipeline %s (reading %s, alpha %g), %d samples x %d steps x %d iterations on %d "
        "threads: %.1f ms\n"
        "status: %s; cost %.1f; goal %s (TTR %.2f s); mean speed %.2f m/s; "
        "%d feasible samples\nwrote %s and %s%s\n",
        std::string(core::choice_name(core::kPipelineNames, pipeline)).c_str(),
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
