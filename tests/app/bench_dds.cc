// DDS telemetry benchmarks (issue 10):
//   - the control side's hand-off of a status snapshot to the telemetry
//     thread (fill the triple-buffer slot with a 10 s plan, publish), with its
//     heap allocations counted;
//   - the control side's hand-off of the rollouts (Planner::copy_rollouts
//     into the rt/ramp/rollouts slot at the shipped dds.rollouts_* defaults);
//   - publish-to-receive latency of rt/ramp/map and rt/ramp/status on
//     loopback: ramp's own Telemetry::step() (encode + dds_write) in this
//     process, a Cyclone reader in a forked second process (its own
//     participant, so samples cross the loopback interface), which takes each
//     sample on a waitset and sends back (CLOCK_MONOTONIC at take) - (header
//     stamp). Reported as manual time per sample; read the median. Each
//     runs twice in the same run: /0 without DDS Security, /1 with it
//     (keys from scripts/security; ramp's identity writes, the operator's
//     reads; governance: discovery and data encrypted), on a domain of its
//     own (Cyclone loads security per domain and process).
//
//   build/bin/bench_dds --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// CYCLONEDDS_URI defaults to config/cyclonedds-loopback.xml (never Cyclone's default).
#include <benchmark/benchmark.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "app/dds/dds_entities.hpp"
#include "app/dds/telemetry.hpp"
#include "ramp/rt/allocation_counter.hpp"
#include "ramp/rt/monotonic_clock.hpp"

namespace ramp::app::dds {
namespace {

// ---- hand-off ----

core::Trajectory ten_second_plan() {
  core::Trajectory t;
  t.status = core::PlanStatus::kOk;
  t.points.resize(201);  // 10 s at 20 Hz, the default horizon
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    auto& p = t.points[i];
    p.t_s = 0.05f * static_cast<float>(i);
    p.x_m = 0.1 * static_cast<double>(i);
    p.v_mps = 2.0f;
    p.cell = core::CellState::kFree;
  }
  return t;
}

// What ControlTask::publish_snapshot does each cycle: every field of the
// snapshot and the plan's states into the writer's slot, then one exchange.
// A telemetry thread takes slots every 10 ms, as Telemetry's loop does.
void BM_StatusSnapshotHandOff(benchmark::State& state) {
  auto box = std::make_unique<rt::Mailbox<ControlSnapshot>>();  // as the stack's ends share it
  const core::Trajectory t = ten_second_plan();
  std::atomic<bool> done{false};
  std::thread telemetry([&] {
    while (!done.load(std::memory_order_relaxed)) {
      if (box->try_take()) benchmark::DoNotOptimize(box->front().cycle);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  std::uint64_t cycle = 0;
  const rt::AllocationScope allocations;
  for (auto _ : state) {
    ControlSnapshot& s = box->back();
    s.cycle = ++cycle;
    s.wake_ns = static_cast<std::int64_t>(cycle) * 50'000'000;
    s.state = DriveState::kDriving;
    s.left_mps = s.right_mps = 1.0;
    s.sent = true;
    s.have_pose = s.goal_active = true;
    s.x_m = s.y_m = s.yaw_rad = s.v_mps = s.wz_radps = s.odom_stamp_s = 0.0;
    s.goal_x_m = 8.0;
    s.goal_y_m = 0.0;
    s.plan_status = static_cast<std::uint8_t>(t.status);
    s.reaches_goal = t.reaches_goal;
    s.time_to_reach_s = t.time_to_reach_s;
    s.feasible_samples = t.feasible_samples;
    const std::size_t n = std::min(t.points.size(), ControlSnapshot::kMaxPlanSteps);
    for (std::size_t i = 0; i < n; ++i) {
      const core::TrajectoryPoint& q = t.points[i];
      s.plan[i] = {q.t_s, q.yaw_rad, q.x_m, q.y_m, q.v_mps, static_cast<std::uint8_t>(q.cell)};
    }
    s.plan_steps = static_cast<std::uint32_t>(n);
    box->publish();
  }
  const auto allocated = allocations.count();
  done = true;
  telemetry.join();
  state.counters["allocations"] = static_cast<double>(allocated);
  state.counters["plan_steps"] = static_cast<double>(t.points.size());
}
BENCHMARK(BM_StatusSnapshotHandOff);

// What ControlTask::publish_rollouts does at dds.rollouts_rate_hz: the
// shipped default planner after one plan on a free 40 m map, its sampled
// rollouts re-integrated into the slot at the default count and stride.
void BM_RolloutsHandOff(benchmark::State& state) {
  const Settings s = default_settings();
  core::Planner planner(s.planner, s.vehicle, s.risk);
  core::TerrainMap map;
  map.resize(200, 200);
  map.origin_x_m = map.origin_y_m = -20.0;
  map.resolution_m = 0.2;
  std::fill(map.state.begin(), map.state.end(), core::CellState::kFree);
  std::fill(map.slope_rad.begin(), map.slope_rad.end(), 0.0f);
  std::fill(map.ascent_yaw_rad.begin(), map.ascent_yaw_rad.end(), 0.0f);
  std::fill(map.elevation_m.begin(), map.elevation_m.end(), 0.0f);
  (void)planner.plan(map, core::VehicleState{}, core::GoalPoint{15.0, 0.0});
  const int count = s.dds.rollouts_count, stride = s.dds.rollouts_step_stride;
  const auto n =
      static_cast<std::size_t>(count) * static_cast<std::size_t>(planner.rollout_points(stride));
  auto box = std::make_unique<rt::Mailbox<RolloutSnapshot>>();  // as the stack's ends share it
  box->init([n](RolloutSnapshot& r) { r.points.resize(n); });
  const rt::AllocationScope allocations;
  std::size_t written = 0;
  for (auto _ : state) {
    RolloutSnapshot& r = box->back();
    r.count = written = planner.copy_rollouts(r.points, count, stride);
    box->publish();
  }
  state.counters["allocations"] = static_cast<double>(allocations.count());
  state.counters["points"] = static_cast<double>(written);
}
BENCHMARK(BM_RolloutsHandOff)->Unit(benchmark::kMicrosecond);

// ---- publish-to-receive ----

constexpr std::uint8_t kMap = 1, kStatus = 2;
constexpr std::uint8_t kSecure = 4;  // or-ed into a topic: received on the secure domain
struct Receipt {
  std::uint8_t topic = 0;
  std::int64_t latency_ns = 0;
};

int g_domain = 0;         // without DDS Security
int g_secure_domain = 0;  // with it
std::string g_keys;       // scripts/security's output
int g_receipts = -1;      // parent's read end
pid_t g_receivers[2] = {0, 0};

DdsSecurityParams identity(const std::string& who) {
  DdsSecurityParams p;
  p.identity_ca = p.permissions_ca = g_keys + "/ca.cert.pem";
  p.identity_certificate = g_keys + "/" + who + "/cert.pem";
  p.private_key = g_keys + "/" + who + "/key.pem";
  p.governance = g_keys + "/governance.p7s";
  p.permissions = g_keys + "/" + who + "/permissions.p7s";
  return p;
}

// Publish-to-take latency from the writer's source timestamp (Cyclone's
// dds_time(), the system clock, shared by both processes): header stamps are
// the data's clock, not the time of the write.
void take_and_report(dds_entity_t reader, std::uint8_t topic, int out) {
  void* samples[4] = {};
  dds_sample_info_t infos[4];
  const dds_return_t n = dds_take(reader, samples, infos, 4, 4);
  const std::int64_t now = dds_time();
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const Receipt r{topic, now - infos[i].source_timestamp};
    if (write(out, &r, sizeof(r)) != static_cast<ssize_t>(sizeof(r))) _exit(0);
  }
  if (n > 0) (void)dds_return_loan(reader, samples, n);
}

// A second process per domain: a reader of each topic, ROS default QoS
// (volatile); on the secure domain with the operator's identity.
[[noreturn]] void receive(int out, bool secure) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  Participant p(secure ? g_secure_domain : g_domain, std::getenv("CYCLONEDDS_URI"), "",
                secure ? identity("operator") : DdsSecurityParams{});
  const std::uint8_t tag = secure ? kSecure : 0;
  const QosSpec q{.reliable = true, .transient_local = false, .depth = 10};
  const auto map = make_reader(p, &nav_msgs_msg_dds__OccupancyGrid__desc, "ramp/map", q);
  const auto status = make_reader(p, &ramp_msgs_msg_dds__Status__desc, "ramp/status", q);
  const dds_entity_t ws = dds_create_waitset(p.handle());
  for (const auto& r : {map, status}) {
    const dds_entity_t cond = dds_create_readcondition(r.entity, DDS_ANY_STATE);
    (void)dds_waitset_attach(ws, cond, r.entity);
  }
  for (;;) {
    dds_attach_t hits[2];
    const dds_return_t n = dds_waitset_wait(ws, hits, 2, DDS_SECS(1));
    for (dds_return_t i = 0; i < n; ++i) {
      if (hits[i] == map.entity) take_and_report(map.entity, kMap | tag, out);
      if (hits[i] == status.entity) take_and_report(status.entity, kStatus | tag, out);
    }
  }
}

bool next_receipt(std::uint8_t topic, std::int64_t& latency_ns, int timeout_ms) {
  for (;;) {
    pollfd fd{g_receipts, POLLIN, 0};
    if (poll(&fd, 1, timeout_ms) != 1) return false;
    Receipt r;
    if (read(g_receipts, &r, sizeof(r)) != static_cast<ssize_t>(sizeof(r))) return false;
    if (r.topic != topic) continue;  // a leftover of the other benchmark
    latency_ns = r.latency_ns;
    return true;
  }
}

// Per-sample percentiles (the reported time is their mean).
void report_latencies(benchmark::State& state, std::vector<std::int64_t>& v) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]) *
           1e-3;
  };
  state.counters["p50_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = at(1.0);
}

// A stack that is never started: the benchmark plays the control cycle and
// the mapper (it fills their mailboxes) and calls the telemetry step itself.
struct Rig {
  Settings settings;
  std::unique_ptr<Stack> stack;
  std::unique_ptr<Participant> participant;
  std::unique_ptr<Telemetry> telemetry;
  // The bench stands in for the mapper and the control cycle: it holds the
  // writer ends of the telemetry's two views.
  rt::MailboxWriter<MapSnapshot> map_out;
  rt::MailboxWriter<ControlSnapshot> control_out;
  explicit Rig(bool secure) {
    settings = load_settings_file(std::string(RAMP_SOURCE_DIR) + "/config/sim.yaml");
    settings.dds.domain_id = secure ? g_secure_domain : g_domain;
    if (secure) settings.dds.security = identity("ramp");
    settings.dds.cmd_rate_hz = settings.dds.plan_rate_hz = 0.0;  // only map and status
    settings.dds.status_rate_hz = 50.0;
    settings.runtime.rt_mode = RtMode::kOff;
    StackOptions o;
    o.use_can = false;
    o.static_pose = PlanarPose{};
    o.telemetry = true;
    stack = std::make_unique<Stack>(settings, o);
    participant = std::make_unique<Participant>(
        settings.dds.domain_id, std::getenv("CYCLONEDDS_URI"), "", settings.dds.security, secure);
    auto map = rt::make_mailbox<MapSnapshot>();
    auto control = rt::make_mailbox<ControlSnapshot>();
    const int cells =
        static_cast<int>(std::lround(settings.map.size_m / settings.map.resolution_m));
    map.writer.init([&](MapSnapshot& m) {
      m.resize(cells, cells);
      m.resolution_m = settings.map.resolution_m;
    });
    TelemetryPorts ports;
    ports.map = std::move(map.reader);
    ports.control = std::move(control.reader);
    telemetry = std::make_unique<Telemetry>(*participant, *stack, std::move(ports));
    map_out = std::move(map.writer);
    control_out = std::move(control.writer);
  }
};

// The map as the mapper exports it (every cell known, a few occupied).
void fill_map(core::TerrainMap& m, std::uint64_t k) {
  for (std::size_t i = 0; i < m.state.size(); ++i) {
    m.state[i] = (i + k) % 97 == 0 ? core::CellState::kOccupied : core::CellState::kFree;
  }
}

// Volatile readers: samples written before the reader matched (with
// security: after the authentication handshake) are gone. Publishes until
// one arrives, then drains what follows.
template <class Publish>
bool until_matched(Publish&& publish, std::uint8_t topic) {
  std::int64_t latency_ns = 0;
  bool matched = false;
  for (int i = 0; i < 250 && !matched; ++i) {
    publish();
    matched = next_receipt(topic, latency_ns, 20);
  }
  while (matched && next_receipt(topic, latency_ns, 100)) {
  }
  return matched;
}

// Each latency benchmark: 200 samples without (/0) and with (/1) DDS Security.
void latency_runs(benchmark::internal::Benchmark* b) {
  b->ArgName("security")->Arg(0)->Arg(1)->UseManualTime()->Iterations(200);
  b->Unit(benchmark::kMicrosecond);
}

void BM_MapPublishToReceive(benchmark::State& state) {
  const bool secure = state.range(0) != 0;
  const std::uint8_t topic = kMap | (secure ? kSecure : 0);
  Rig rig(secure);
  auto& box = rig.map_out;
  std::vector<std::int64_t> latencies;
  latencies.reserve(static_cast<std::size_t>(state.max_iterations));
  std::uint64_t k = 0;
  const auto publish = [&] {
    fill_map(box.back(), ++k);
    box.publish();
    rig.telemetry->step(rt::monotonic_now_ns());
  };
  if (!until_matched(publish, topic)) {
    state.SkipWithError("the reader never matched");
    return;
  }
  for (auto _ : state) {
    publish();
    std::int64_t latency_ns = 0;
    if (!next_receipt(topic, latency_ns, 5000)) {
      state.SkipWithError("no map received within 5 s");
      break;
    }
    state.SetIterationTime(static_cast<double>(latency_ns) * 1e-9);
    latencies.push_back(latency_ns);
  }
  report_latencies(state, latencies);
  state.counters["cells"] = static_cast<double>(box.back().state.size());
}
BENCHMARK(BM_MapPublishToReceive)->Apply(latency_runs);

void BM_StatusPublishToReceive(benchmark::State& state) {
  const bool secure = state.range(0) != 0;
  const std::uint8_t topic = kStatus | (secure ? kSecure : 0);
  Rig rig(secure);
  auto& box = rig.control_out;
  const std::int64_t period_ns = static_cast<std::int64_t>(1e9 / rig.settings.dds.status_rate_hz);
  std::uint64_t cycle = 0;
  std::int64_t latency_ns = 0;
  std::vector<std::int64_t> latencies;
  latencies.reserve(static_cast<std::size_t>(state.max_iterations));
  auto publish = [&] {
    box.back().cycle = ++cycle;
    box.publish();
    rt::sleep_until_ns(rt::monotonic_now_ns() + period_ns);
    rig.telemetry->step(rt::monotonic_now_ns());
  };
  if (!until_matched(publish, topic)) {
    state.SkipWithError("the reader never matched");
    return;
  }
  for (auto _ : state) {
    publish();
    if (!next_receipt(topic, latency_ns, 5000)) {
      state.SkipWithError("no status received within 5 s");
      break;
    }
    state.SetIterationTime(static_cast<double>(latency_ns) * 1e-9);
    latencies.push_back(latency_ns);
  }
  report_latencies(state, latencies);
}
BENCHMARK(BM_StatusPublishToReceive)->Apply(latency_runs);

}  // namespace
}  // namespace ramp::app::dds

int main(int argc, char** argv) {
  using namespace ramp::app::dds;
  setenv("CYCLONEDDS_URI", "file://" RAMP_SOURCE_DIR "/config/cyclonedds-loopback.xml", 0);
  g_domain = 180 + static_cast<int>(getpid() % 20);
  g_secure_domain = g_domain + 20;
  char keys[] = "/tmp/ramp-bench-dds-XXXXXX";
  if (mkdtemp(keys) == nullptr) return 1;
  g_keys = std::string(keys) + "/keys";
  const std::string make_keys =
      std::string(RAMP_SOURCE_DIR) + "/scripts/security " + g_keys + " > /dev/null";
  if (std::system(make_keys.c_str()) != 0) return 1;
  // Fork before any thread or DDS entity exists.
  int fds[2];
  if (pipe(fds) != 0) return 1;
  for (int secure = 0; secure < 2; ++secure) {
    g_receivers[secure] = fork();
    if (g_receivers[secure] == 0) {
      close(fds[0]);
      receive(fds[1], secure != 0);
    }
  }
  close(fds[1]);
  g_receipts = fds[0];
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (const pid_t r : g_receivers) {
    kill(r, SIGTERM);
    waitpid(r, nullptr, 0);
  }
  (void)std::system(("rm -rf " + std::string(keys)).c_str());
  return 0;
}
