#include "savitzky_golay.hpp"

namespace ramp::core::plan_detail {

SavitzkyGolay::SavitzkyGolay(int half_window, int length)
    : half_window_(half_window < 0 ? 0 : half_window), length_(length) {
  // Quadratic (= cubic) smoothing weights, Savitzky & Golay (1964):
  // c_j = (3 (3n^2 + 3n - 1) - 15 j^2) / ((2n + 1)(4n^2 + 4n - 3)).
  const double n = half_window_;
  const double den = (2.0 * n + 1.0) * (4.0 * n * n + 4.0 * n - 3.0);
  for (int j = -half_window_; j <= half_window_; ++j) {
    coeffs_.push_back(
        static_cast<float>((3.0 * (3.0 * n * n + 3.0 * n - 1.0) - 15.0 * j * j) / den));
  }
  padded_.resize(static_cast<std::size_t>(length_ + 2 * half_window_));
}

void SavitzkyGolay::apply(float* values, float before) noexcept {
  if (half_window_ == 0 || length_ <= 0) return;
  const int n = half_window_;
  for (int i = 0; i < n; ++i) padded_[i] = before;
  for (int i = 0; i < length_; ++i) padded_[n + i] = values[i];
  for (int i = 0; i < n; ++i) padded_[n + length_ + i] = values[length_ - 1];
  for (int i = 0; i < length_; ++i) {
    float acc = 0.0f;
    for (int j = 0; j <= 2 * n; ++j) acc += coeffs_[j] * padded_[i + j];
    values[i] = acc;
  }
}

}  // namespace ramp::core::plan_detail
