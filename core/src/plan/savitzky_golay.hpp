// Savitzky-Golay smoothing of a control sequence (quadratic fit, window 2n+1).
#pragma once

#include <vector>

namespace ramp::core::plan_detail {

class SavitzkyGolay {
 public:
  // Allocates the coefficient and scratch buffers for sequences of `length`.
  SavitzkyGolay(int half_window, int length);

  // Smooths values[0 .. length) in place. Samples before the start read as
  // `before` (the wheel speed the robot has now), after the end as the last
  // value. Allocation-free.
  void apply(float* values, float before) noexcept;

 private:
  int half_window_;
  int length_;
  std::vector<float> coeffs_;
  std::vector<float> padded_;
};

}  // namespace ramp::core::plan_detail
