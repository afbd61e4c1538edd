#include "ramp/hal/lidar/decode_status.hpp"

namespace ramp::hal {

const char* to_string(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kWrongSize:
      return "wrong size";
    case DecodeStatus::kBadBlockFlag:
      return "bad block flag";
    case DecodeStatus::kProductMismatch:
      return "product byte / profile mismatch";
    case DecodeStatus::kLate:
      return "late packet of a previous frame";
    case DecodeStatus::kBadColumn:
      return "bad column";
  }
  return "?";
}

}  // namespace ramp::hal
