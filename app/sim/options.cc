#include "app/sim/options.hpp"

#include <limits>
#include <sstream>
#include <stdexcept>

#include "app/cli/arg_parse.hpp"
#include "app/config/settings.hpp"
#include "app/sim/shard.hpp"

namespace ramp::sim {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, sep);) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

void add_scenario_file(CLI::App& app, Options& o) {
  app.add_option("--scenario", o.scenario, "the scenario file (config/scenarios/*.yaml)")
      ->type_name("FILE");
}

void add_family_file(CLI::App& app, Options& o) {
  app.add_option("--family", o.family,
                 "a scenario family (config/scenarios/families/*.yaml): the trial's seed "
                 "samples its scenario")
      ->type_name("FILE");
}

void add_robot(CLI::App& app, Options& o) {
  app.add_option("--config", o.config, "the robot config, in place of the scenario's robot_config")
      ->type_name("FILE");
  app::add_number(app, "--alpha-scale", o.alpha_scale, {.lo = 1e-6, .hi = 1e9},
                  "the rampNN pipelines' risk scale (default: the robot's)")
      ->type_name("S");
}

void add_pipelines(CLI::App& app, Options& o, const std::string& help) {
  app.add_option_function<std::string>(
         "--pipelines,--pipeline", [&o](const std::string& v) { o.pipelines = split(v, ','); },
         help)
      ->type_name("P1,P2,..");
}

void add_seed(CLI::App& app, Options& o, const std::string& help) {
  app::add_integer(app, "--seed", o.seed, 0, std::numeric_limits<long long>::max(), help);
}

CLI::Option* add_out(CLI::App& app, Options& o, const std::string& help) {
  return app.add_option("--out", o.out, help)->type_name("DIR");
}

void add_no_figures(CLI::App& app, Options& o) {
  app.add_flag_callback(
      "--no-figures", [&o] { o.figures = false; },
      "summary and tables only, no figures (python3-matplotlib)");
}

void add_shard(CLI::App& app, Options& o) {
  app.add_option_function<std::string>(
         "--shard",
         [&o](const std::string& text) {
           const Shard s = parse_shard("--shard", text);
           o.shard_index = s.index;
           o.shard_count = s.count;
           o.shard_from = "--shard";
         },
         "run every N-th trial from the I-th (0-based); default: the array job's task "
         "(SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT, or JOB_COMPLETION_INDEX of "
         "RAMP_SHARD_COUNT), else the whole experiment")
      ->type_name("I/N");
}

void add_experiment(CLI::App& app, Options& o) {
  add_scenario_file(app, o);
  add_family_file(app, o);
  add_robot(app, o);
  add_pipelines(app, o, "the pipelines, each running every trial (e.g. p1,p2,p3,ramp25,ramp60)");
  app.get_option("--pipelines")->required();
  app::add_integer(app, "--trials", o.trials, 1, 100000, "trials a pipeline");
  add_seed(app, o, "trial i's seed is S + i (a family: its scenario's too)");
  app::add_integer(app, "--jobs", o.jobs, 0, 256, "trials side by side (0: one a core)");
  add_shard(app, o);
  add_no_figures(app, o);
  app.add_flag("--resume", o.resume,
               "keep the trials already in DIR/trials.csv (of the same manifest.json) and run "
               "the rest");
  add_out(app, o, "trials.csv, manifest.json, traces/, summary.md, figures")->required();
}

// Where the physics runs and how late it may be before the trial is invalid.
void add_hil_real_time(CLI::App& app, Options& o) {
  app::add_integer(app, "--physics-priority", o.physics_priority, 0, 99,
                   "SCHED_FIFO priority of the physics thread, 0: SCHED_OTHER (default: one "
                   "above ramp's highest runtime priority)");
  app::add_integer(app, "--physics-cpu", o.physics_cpu, -1, 1023,
                   "the CPU the physics thread is pinned to, -1: any (default: the last one)");
  app::add_choice(app, "--ramp-rt", o.ramp_rt, app::kRtModeNames,
                  "ramp's runtime.rt_mode for the trial, in place of the config's: its threads "
                  "at their SCHED_FIFO priorities as on the robot, the physics above them")
      ->default_str(std::string(app::kRtModeNames[static_cast<std::size_t>(o.ramp_rt)].first));
  app::add_number(app, "--max-p99-late-ms", o.max_p99_late_ms, app::kPositive,
                  "physics lateness p99 beyond this makes the trial invalid");
  app::add_number(app, "--max-late-ms", o.max_late_ms, app::kPositive,
                  "any physics step later than this makes the trial invalid");
}

// A ramp on another computer: the bench writes DIR/ramp.yaml for it and waits.
void add_hil_target(CLI::App& app, Options& o) {
  app.add_option_function<std::string>(
         "--target-lidar",
         [&o](const std::string& v) {
           const auto colon = v.rfind(':');
           if (colon == std::string::npos || colon == 0) {
             throw CLI::ValidationError("--target-lidar", v + ": allowed: ADDRESS:PORT");
           }
           o.target_lidar_address = v.substr(0, colon);
           try {
             o.target_lidar_port = std::stoi(v.substr(colon + 1));
           } catch (const std::exception&) {
             throw CLI::ValidationError("--target-lidar", v + ": allowed: ADDRESS:PORT");
           }
         },
         "a ramp on another computer: its LiDAR port there (it runs DIR/ramp.yaml, which "
         "the bench writes, and the bench waits for it)")
      ->type_name("ADDRESS:PORT");
  app.add_option("--target-can", o.target_can,
                 "with --target-lidar: the drives on this SocketCAN interface")
      ->type_name("IFACE");
  app.add_option("--target-can-socket", o.target_can_socket,
                 "with --target-lidar: the drives on the seqpacket transport at this path "
                 "(default DIR/can.sock)")
      ->type_name("PATH");
  app.add_option("--target-dds", o.target_dds,
                 "the Cyclone DDS configuration for both sides' DDS (default: CYCLONEDDS_URI, "
                 "else loopback)")
      ->type_name("FILE");
}

void add_hil(CLI::App& app, Options& o) {
  add_scenario_file(app, o);
  add_family_file(app, o);  // refused with the way to a family's sample (check_source)
  add_robot(app, o);
  add_pipelines(app, o, "the pipeline (default ramp)");
  add_seed(app, o, "the trial's seed");
  add_out(app, o, "the trial's files (default /tmp/ramp-hil-PID)");
  app.add_option("--ramp", o.ramp_binary, "the onboard binary (default: the one built with this)")
      ->type_name("BINARY");
  app.add_flag_callback(
      "--no-sil", [&o] { o.sil = false; },
      "the HIL trial only, without the SIL trial and the comparison");
  app.add_flag("--frames", o.frames, "the robot's map and plan every 0.5 s as pictures");
  app.add_flag("--record", o.record,
               "the trial to MCAP: DIR/hil/ramp.mcap (the robot's own recording, ramp --record) "
               "and DIR/hil/ground_truth.mcap (the vehicle's true pose)");
  add_hil_real_time(app, o);
  add_hil_target(app, o);
}

// Which scenario a command runs, named once: --scenario or --family.
void check_source(const std::string& command, const Options& o) {
  if (command == "merge" || command == "check-scenario") return;
  if (command == "sample-family") {
    if (o.family.empty()) throw app::ConfigError({"sample-family: name the family file"});
    return;
  }
  if (!o.scenario.empty() && !o.family.empty()) {
    throw app::ConfigError({"--scenario and --family: give one of them"});
  }
  if (command == "hil" && !o.family.empty()) {
    throw app::ConfigError(
        {"hil: --family: allowed: --scenario FILE (write a family's sample "
         "with `ramp-sim sample-family F --seed N --out FILE`)"});
  }
  if (o.target_lidar_address.empty() && (!o.target_can.empty() || !o.target_can_socket.empty())) {
    throw app::ConfigError(
        {"hil --target-can / --target-can-socket: allowed only with "
         "--target-lidar ADDRESS:PORT (a ramp on another computer)"});
  }
  if (!o.target_can.empty() && !o.target_can_socket.empty()) {
    throw app::ConfigError({"hil --target-can and --target-can-socket: give one of them"});
  }
  if (o.scenario.empty() && o.family.empty()) {
    throw app::ConfigError({"--scenario FILE or --family FILE is required"});
  }
  if (!o.write_scenario.empty() && (command != "run" || o.family.empty())) {
    throw app::ConfigError({"--write-scenario: allowed only with run --family"});
  }
}

}  // namespace

void add_command_options(CLI::App& app, const std::string& command, Options& o) {
  if (command == "check-scenario") {
    app.add_option("FILE", o.scenario, "the scenario file")->required();
  } else if (command == "run") {
    add_scenario_file(app, o);
    add_family_file(app, o);
    add_robot(app, o);
    add_pipelines(app, o, "the pipeline (default ramp)");
    add_seed(app, o, "the trial's seed (a family: its scenario's too)");
    add_out(app, o, "trials.csv and trace.csv of the trial");
    app.add_option("--write-scenario", o.write_scenario,
                   "with --family: the sampled scenario as a file (written before the trial)")
        ->type_name("FILE");
  } else if (command == "sample-family") {
    app.add_option("FILE,--family", o.family, "the family file")->type_name("FILE");
    add_seed(app, o, "the sample's seed");
    add_out(app, o, "the sampled scenario's file (default: printed)")->type_name("FILE");
  } else if (command == "experiment") {
    add_experiment(app, o);
  } else if (command == "merge") {
    add_out(app, o, "the merged trials.csv, manifest.json, summary and figures")->required();
    add_no_figures(app, o);
    app.add_option("PART_DIR", o.parts, "the --out directories of the shards")
        ->required()
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  } else if (command == "hil") {
    add_hil(app, o);
  } else {
    throw std::logic_error("ramp-sim: no command '" + command + "'");
  }
}

void finish_options(const std::string& command, Options& o) {
  check_source(command, o);
  if (command != "experiment" || !o.shard_from.empty()) return;
  if (const auto s = shard_from_environment()) {
    o.shard_index = s->index;
    o.shard_count = s->count;
    o.shard_from = s->from;
  }
}

Options parse_options(const std::vector<std::string>& args) {
  if (args.empty()) throw app::ConfigError({"ramp-sim: name a command"});
  Options o;
  CLI::App app("", "ramp-sim " + args[0]);
  app::setup_command(app);
  add_command_options(app, args[0], o);
  std::vector<std::string> reversed(args.rbegin(), args.rend() - 1);  // CLI11 pops from the back
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw app::ConfigError({app.get_name() + ": " + e.what()});
  }
  finish_options(args[0], o);
  return o;
}

}  // namespace ramp::sim
