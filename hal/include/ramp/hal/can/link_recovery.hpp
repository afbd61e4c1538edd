// When a CAN link is declared dead and when to try it again: exponential
// back-off between configured bounds (PX4 drivers' reset-after-failures
// pattern). Pure bookkeeping on now_s; noexcept, allocation-free.
#pragma once

#include <cstdint>

namespace ramp::hal {

class LinkRecovery {
 public:
  // Consecutive refused sends after which the link counts as dead: one bad
  // cycle is congestion, ten in a row is a cable or a controller gone.
  static constexpr int kSendFailuresForLoss = 10;

  LinkRecovery(double backoff_min_s, double backoff_max_s) noexcept
      : min_s_(backoff_min_s),
        max_s_(backoff_max_s < backoff_min_s ? backoff_min_s : backoff_max_s),
        backoff_s_(backoff_min_s) {}

  // The link died at now_s: retry after the current back-off.
  void lost(double now_s) noexcept {
    down_ = true;
    retry_at_s_ = now_s + backoff_s_;
    send_failures_ = 0;
  }
  [[nodiscard]] bool down() const noexcept { return down_; }
  [[nodiscard]] bool retry_due(double now_s) const noexcept {
    return down_ && now_s >= retry_at_s_;
  }
  // A retry could not even open the link: wait twice as long.
  void retry_failed(double now_s) noexcept {
    grow();
    retry_at_s_ = now_s + backoff_s_;
  }
  // A retry opened the link; bring-up runs now. If it dies again before it
  // is operational, the next wait is longer.
  void retrying() noexcept {
    down_ = false;
    grow();
  }
  // Operational again: the next loss starts from the shortest wait.
  void up() noexcept { backoff_s_ = min_s_; }
  // Returns true when this refusal makes the link dead.
  [[nodiscard]] bool send_failed() noexcept { return ++send_failures_ >= kSendFailuresForLoss; }
  void send_ok() noexcept { send_failures_ = 0; }
  [[nodiscard]] double backoff_s() const noexcept { return backoff_s_; }

 private:
  void grow() noexcept { backoff_s_ = backoff_s_ * 2.0 > max_s_ ? max_s_ : backoff_s_ * 2.0; }

  double min_s_, max_s_, backoff_s_;
  double retry_at_s_ = 0.0;
  int send_failures_ = 0;
  bool down_ = false;
};

}  // namespace ramp::hal
