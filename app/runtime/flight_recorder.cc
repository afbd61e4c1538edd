#include "app/runtime/flight_recorder.hpp"

#include <cmath>

#include "ramp/rt/record_schema.hpp"

namespace ramp::app {

FlightRecorder::FlightRecorder(const FlightRecorderParams& params, double rate_hz) {
  const auto slots = static_cast<std::uint64_t>(std::ceil(params.duration_s * rate_hz));
  std::string error;
  const rt::RingOpenStatus st = ring_.open(params.path, sizeof(FlightRecord), slots,
                                           rt::record_schema<FlightRecord>(), error);
  if (st == rt::RingOpenStatus::kOk || st == rt::RingOpenStatus::kOff) return;
  ++counters_.open_failures;
  problem_ = params.path + ": " + rt::ring_open_status_name(st) + " (" + error + ")";
}

}  // namespace ramp::app
