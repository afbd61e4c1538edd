// ramp-sim's command line (CLI11, as ramp's): --help for every command, exit
// status 2 on a usage error with the flag named, the options callers use.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "app/sim/experiment.hpp"
#include "sim_fixture.hpp"

namespace ramp::sim {
namespace {

struct Outcome {
  int status = -1;
  std::string output;  // stdout and stderr
};

Outcome shell(const std::string& command_line) {
  Outcome r;
  const std::string command = command_line + " 2>&1";
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int s = pclose(p);
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return r;
}

Outcome ramp_sim(const std::string& args) {
  return shell(std::string(RAMP_SIM_BINARY) + " " + args);
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

TEST(SimCli, EveryCommandHasHelp) {
  const Outcome top = ramp_sim("--help");
  EXPECT_EQ(top.status, 0);
  for (const char* command :
       {"check-scenario", "run", "sample-family", "experiment", "merge", "hil"}) {
    EXPECT_NE(top.output.find(std::string("ramp-sim ") + command), std::string::npos) << command;
    const Outcome help = ramp_sim(std::string(command) + " --help");
    EXPECT_EQ(help.status, 0) << command << help.output;
    EXPECT_NE(help.output.find(std::string("ramp-sim ") + command), std::string::npos)
        << help.output;
  }
  const Outcome experiment = ramp_sim("experiment --help");
  for (const char* flag : {"--scenario", "--family", "--config", "--pipelines", "--trials",
                           "--seed", "--jobs", "--shard", "--alpha-scale", "--no-figures",
                           "--resume", "--out", "SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"}) {
    EXPECT_NE(experiment.output.find(flag), std::string::npos) << flag << experiment.output;
  }
  const Outcome hil = ramp_sim("hil --help");
  for (const char* flag : {"--ramp", "--no-sil", "--frames"}) {
    EXPECT_NE(hil.output.find(flag), std::string::npos) << flag << hil.output;
  }
}

TEST(SimCli, UsageErrorsExitTwoNamingTheFlag) {
  EXPECT_EQ(ramp_sim("").status, 2);
  const Outcome unknown = ramp_sim("fly");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.output.find("unknown command 'fly'"), std::string::npos) << unknown.output;
  const Outcome flag = ramp_sim("experiment --scenario s.yaml --pipelines p1 --out o --bogus");
  EXPECT_EQ(flag.status, 2);
  EXPECT_NE(flag.output.find("--bogus"), std::string::npos) << flag.output;
  const Outcome trials = ramp_sim("experiment --scenario s.yaml --pipelines p1 --out o --trials 0");
  EXPECT_EQ(trials.status, 2);
  EXPECT_NE(trials.output.find("--trials: wants a whole number in 1..100000, found '0'"),
            std::string::npos)
      << trials.output;
  const Outcome out = ramp_sim("experiment --scenario s.yaml --pipelines p1");
  EXPECT_EQ(out.status, 2);
  EXPECT_NE(out.output.find("--out"), std::string::npos) << out.output;
  const Outcome source = ramp_sim("run --seed 3");
  EXPECT_EQ(source.status, 2);
  EXPECT_NE(source.output.find("--scenario FILE or --family FILE is required"), std::string::npos)
      << source.output;
  EXPECT_EQ(ramp_sim("merge --out o").status, 2);  // no part directory
}

// The options of the scripts and docs, parsed in-process.
TEST(SimCli, TheCallersOptionsMeanWhatTheyDid) {
  const Options e =
      parse_options({"experiment", "--family", "f.yaml", "--pipelines", "p1,ramp60", "--trials",
                     "3", "--seed", "11", "--jobs", "2", "--out", "o", "--shard", "1/4",
                     "--alpha-scale", "0.5", "--no-figures", "--resume"});
  EXPECT_EQ(e.family, "f.yaml");
  EXPECT_EQ(e.pipelines, (std::vector<std::string>{"p1", "ramp60"}));
  EXPECT_EQ(e.trials, 3);
  EXPECT_EQ(e.seed, 11u);
  EXPECT_EQ(e.jobs, 2);
  EXPECT_EQ(e.shard_index, 1);
  EXPECT_EQ(e.shard_count, 4);
  EXPECT_DOUBLE_EQ(e.alpha_scale, 0.5);
  EXPECT_FALSE(e.figures);
  EXPECT_TRUE(e.resume);
  const Options r = parse_options({"run", "--scenario", "s.yaml", "--pipeline", "ramp60"});
  EXPECT_EQ(r.pipelines, (std::vector<std::string>{"ramp60"}));
  EXPECT_EQ(r.seed, 1u);
  const Options m = parse_options({"merge", "--out", "all", "a", "b", "c"});
  EXPECT_EQ(m.parts, (std::vector<std::string>{"a", "b", "c"}));
  const Options h = parse_options({"hil", "--scenario", "s.yaml", "--ramp", "/bin/ramp", "--no-sil",
                                   "--frames", "--seed", "2"});
  EXPECT_EQ(h.ramp_binary, "/bin/ramp");
  EXPECT_FALSE(h.sil);
  EXPECT_TRUE(h.frames);
  EXPECT_EQ(parse_options({"check-scenario", "s.yaml"}).scenario, "s.yaml");
  EXPECT_EQ(parse_options({"sample-family", "--family", "f.yaml"}).family, "f.yaml");
}

// The cluster files of docs/cluster/ run ramp-sim with options it takes, one
// shard a task, resuming.
TEST(SimCli, ClusterFilesRunOneShardATaskResuming) {
  const std::string dir = std::string(RAMP_SOURCE_DIR) + "/docs/cluster/";
  // The Slurm script with `echo` for ramp-sim prints the command line.
  const Outcome printed =
      shell("cd " + std::string(RAMP_SOURCE_DIR) + " && RAMP_SIM=echo SLURM_ARRAY_TASK_ID=2 bash " +
            dir + "experiment.sbatch");
  ASSERT_EQ(printed.status, 0) << printed.output;
  {
    const test::ScopedEnv id("SLURM_ARRAY_TASK_ID", "2"), n("SLURM_ARRAY_TASK_COUNT", "8");
    const Options o = parse_options(words(printed.output));
    EXPECT_EQ(o.shard_index, 2);
    EXPECT_EQ(o.shard_count, 8);
    EXPECT_TRUE(o.resume);
    EXPECT_EQ(o.out, "out/hill30-parts/part2");
  }
  const YAML::Node job = YAML::LoadFile(dir + "experiment-job.yaml");
  EXPECT_EQ(job["spec"]["completionMode"].as<std::string>(), "Indexed");
  const YAML::Node container = job["spec"]["template"]["spec"]["containers"][0];
  std::string count;
  for (const auto& e : container["env"]) {
    if (e["name"].as<std::string>() == "RAMP_SHARD_COUNT") count = e["value"].as<std::string>();
  }
  EXPECT_EQ(count, job["spec"]["completions"].as<std::string>());
  const test::ScopedEnv index("JOB_COMPLETION_INDEX", "5"), n("RAMP_SHARD_COUNT", count.c_str());
  // The pod's command line from the word after the binary.
  const std::vector<std::string> line = words(container["args"][0].as<std::string>());
  ASSERT_GE(line.size(), 3u);
  ASSERT_EQ(line[1], "build/bin/ramp-sim");
  const Options o = parse_options(std::vector<std::string>(line.begin() + 2, line.end()));
  EXPECT_EQ(o.shard_index, 5);
  EXPECT_EQ(std::to_string(o.shard_count), count);
  EXPECT_TRUE(o.resume);
  EXPECT_EQ(o.out,
            "/results/hill30-parts/part$JOB_COMPLETION_INDEX");  // the pod's shell expands it
}

}  // namespace
}  // namespace ramp::sim
