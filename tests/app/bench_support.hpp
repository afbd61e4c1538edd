// What the whole-stack benches share: a latency histogram as a line of
// figures (p50, p99, max in ms), and a config set to replay a capture.
#pragma once

#include <cstdio>
#include <string>

#include "app/config/settings.hpp"
#include "ramp/rt/latency_histogram.hpp"

namespace ramp::bench {

inline double ms(std::uint64_t ns) { return static_cast<double>(ns) * 1e-6; }

inline void print_hist(const char* name, const rt::LatencyHistogram& h) {
  std::printf("%-34s n %8llu  p50 %8.3f  p99 %8.3f  max %8.3f ms\n", name,
              static_cast<unsigned long long>(h.count()), ms(h.percentile_ns(0.5)),
              ms(h.percentile_ns(0.99)), ms(h.max_ns()));
}

// The overrides `ramp replay` applies, through the same validation: the
// capture in place of the LiDAR (calibration "": the config's).
inline app::Settings replay_settings(const std::string& config, const std::string& pcap,
                                     const std::string& model, const std::string& calibration) {
  app::Settings s = app::load_settings_file(config);
  std::string yaml =
      "lidar:\n  source: pcap\n  pcap_file: \"" + pcap + "\"\n  model: " + model + "\n";
  if (!calibration.empty()) yaml += "  calibration_file: \"" + calibration + "\"\n";
  const app::Settings o = app::load_settings_text(yaml, "bench");
  s.lidar.source = o.lidar.source;
  s.lidar.pcap_file = o.lidar.pcap_file;
  s.lidar.model = o.lidar.model;
  if (!calibration.empty()) s.lidar.calibration_file = o.lidar.calibration_file;
  s.lidar.allowed_sources.clear();
  return s;
}

}  // namespace ramp::bench
