// The status line and the final report, both produced by walking the
// stack's visit() descriptions (Stack::visit, Stack::visit_timings): a
// counter or a stage added to a task shows up here without an edit.
#include <cinttypes>
#include <cstdio>
#include <string>

#include "app/runtime/stack.hpp"
#include "ramp/rt/counter_schema.hpp"

namespace ramp::app {
namespace {

double ms(std::uint64_t ns) { return static_cast<double>(ns) * 1e-6; }

// "decode 0.12/0.10/0.31/0.90" : last/p50/p99/max in ms.
struct TimingLine {
  std::string out;
  void timing(const char* name, const rt::LatencyHistogram& h, std::int64_t last_ns,
              const char* /*meaning*/) {
    if (h.count() == 0) return;
    char b[128];
    if (last_ns >= 0) {
      std::snprintf(b, sizeof b, " %s %.2f/%.2f/%.2f/%.2f", name,
                    ms(static_cast<std::uint64_t>(last_ns)), ms(h.percentile_ns(0.5)),
                    ms(h.percentile_ns(0.99)), ms(h.max_ns()));
    } else {
      std::snprintf(b, sizeof b, " %s -/%.2f/%.2f/%.2f", name, ms(h.percentile_ns(0.5)),
                    ms(h.percentile_ns(0.99)), ms(h.max_ns()));
    }
    out += b;
  }
};

struct TimingTable {
  std::string out;
  void timing(const char* name, const rt::LatencyHistogram& h, std::int64_t last_ns,
              const char* meaning) {
    char b[256];
    char last[32] = "-";
    if (last_ns >= 0)
      std::snprintf(last, sizeof last, "%.3f", ms(static_cast<std::uint64_t>(last_ns)));
    std::snprintf(b, sizeof b, "  %-10s %10" PRIu64 " %9s %9.3f %9.3f %9.3f  %s\n", name, h.count(),
                  last, ms(h.percentile_ns(0.5)), ms(h.percentile_ns(0.99)), ms(h.max_ns()),
                  meaning);
    out += b;
  }
};

}  // namespace

std::string Stack::wheel_text() const {
  if (!wheels_) return "";
  const hal::WheelFeedback fb = graph_.control->status().wheels.feedback();
  char b[160];
  if (hal::format_wheel_fault(fb, settings_.can, b, sizeof b) > 0) return b;
  return std::string("CAN ") + hal::to_string(fb.phase);
}

// State, wheels, stage timings (last/p50/p99/max ms), then every counter that
// moved since the previous line, as name+delta.
std::string Stack::status_line() {
  const ControlStatus& s = graph_.control->status();
  char head[256];
  std::snprintf(head, sizeof head, "%s | cmd L %+5.2f R %+5.2f m/s",
                drive_state_name(s.state.load()), s.left_mps.load(), s.right_mps.load());
  std::string line = head;
  if (wheels_) {
    const auto& w = s.wheels;
    char b[96];
    if (w.velocity_fresh.load()) {
      std::snprintf(b, sizeof b, " measured L %+5.2f R %+5.2f", w.measured_left_mps.load(),
                    w.measured_right_mps.load());
    } else {
      std::snprintf(b, sizeof b, " measured stale");
    }
    line += b;
    line += " | " + wheel_text();
  }
  TimingLine t;
  visit_timings(t);
  line += " | ms last/p50/p99/max:" + t.out;
  std::size_t i = 0;
  std::string moved;
  rt::for_each_counter(*this, [&](const rt::CounterInfo& c) {
    if (i >= last_values_.size()) last_values_.push_back(0);
    const std::uint64_t before = last_values_[i];
    last_values_[i++] = c.value;
    if (c.value == before) return;
    moved += ' ';
    moved += c.name;
    moved += c.value > before ? '+' : '-';
    moved += std::to_string(c.value > before ? c.value - before : before - c.value);
  });
  if (!moved.empty()) line += " |" + moved;
  return line;
}

std::string Stack::final_report() const {
  const ControlStatus& s = graph_.control->status();
  std::string out = std::string("state: ") + drive_state_name(s.state.load()) + "\n";
  if (wheels_) out += "wheels: " + wheel_text() + "\n";
  if (!failure_.empty()) out += "failure: " + failure_ + "\n";
  if (dma_latency_) {
    out += dma_latency_->granted()
               ? "cpu_dma_latency: held at " + std::to_string(dma_latency_->latency_us()) + " us\n"
               : "cpu_dma_latency: not granted (" + dma_latency_->warning() + ")\n";
  }
  TimingTable t;
  visit_timings(t);
  char head[160];
  std::snprintf(head, sizeof head, "stage timing [ms]:\n  %-10s %10s %9s %9s %9s %9s\n", "stage",
                "samples", "last", "p50", "p99", "max");
  out += head + t.out;
  out += "counters:\n";
  rt::for_each_counter(*this, [&](const rt::CounterInfo& c) {
    char b[320];
    std::snprintf(b, sizeof b, "  %-42s %14" PRIu64 " %-9s %s\n", c.name, c.value, c.unit,
                  c.meaning);
    out += b;
  });
  return out;
}

}  // namespace ramp::app
