// The robot's recent trajectory: a lock-free, time-indexed ring of odometry
// samples (base_link in odom, with the twist), written by the odometry input
// and read by the mapper (a pose for every point's own time: deskew) and the
// control cycle (the newest pose and its twist).
//
// One writer thread, any number of reader threads. Every slot is a seqlock
// whose fields are relaxed atomics, so a reader never blocks the writer and a
// torn read is detected and retried (and TSan sees no plain data race). A
// slow reader that the writer laps gets kContended, never a mixed sample.
// Capacity is fixed at construction; nothing allocates afterwards.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "ramp/core/types.hpp"
#include "ramp/rt/channel.hpp"

namespace ramp::app {

// One odometry sample. stamp_s is the header stamp, in the state estimator's
// clock, used as given; received_ns is CLOCK_MONOTONIC at arrival (what the
// odometry watchdog measures staleness with).
struct OdomSample {
  double stamp_s = 0.0;
  std::int64_t received_ns = 0;
  core::Pose3 pose;     // base_link in odom
  double vx_mps = 0.0;  // twist in base_link (nav_msgs/Odometry child frame)
  double vy_mps = 0.0;
  double wz_radps = 0.0;
};

enum class PushStatus : std::uint8_t { kOk, kNonFinite, kBackwards };
enum class ReadStatus : std::uint8_t {
  kOk,
  kEmpty,      // nothing pushed yet
  kBefore,     // the time asked for is older than the oldest sample kept
  kAfter,      // newer than the newest sample (the newest is used)
  kContended,  // the writer lapped the reader three times: try later
};

class PoseHistory {
 public:
  // Configuration time. capacity is rounded up to a power of two (>= 4).
  explicit PoseHistory(std::size_t capacity = 256);
  PoseHistory(const PoseHistory&) = delete;
  PoseHistory& operator=(const PoseHistory&) = delete;

  // Writer thread only. Rejects a non-finite sample or one whose stamp does
  // not increase (both counted by the caller). Real-time safe.
  [[nodiscard]] PushStatus push(const OdomSample& s) noexcept;

  // Any thread, real-time safe. The newest sample.
  [[nodiscard]] ReadStatus latest(OdomSample& out) const noexcept;
  // The samples covering [t0_s, t1_s], oldest first: the last one at or
  // before t0_s, every one inside, the first one at or after t1_s (as far as
  // kept and as `out` holds). `n` = how many were written. kBefore / kAfter
  // say which end is not covered; the samples returned are still the nearest.
  [[nodiscard]] ReadStatus window(double t0_s, double t1_s, std::span<core::StampedPose> out,
                                  std::size_t& n) const noexcept;
  // The pose at t_s, interpolated (linear translation, slerp rotation);
  // clamped to the nearest sample outside the history (status says so).
  [[nodiscard]] ReadStatus at(double t_s, core::Pose3& out) const noexcept;

  [[nodiscard]] std::uint64_t pushed() const noexcept {
    return count_.load(std::memory_order_acquire);
  }
  [[nodiscard]] std::size_t capacity() const noexcept { return mask_ + 1; }

 private:
  static constexpr int kFields = 11;  // stamp, x y z, qx qy qz qw, vx vy wz
  struct alignas(64) Slot {
    // 2 i + 1 while sample i is being written, 2 i + 2 once it is complete.
    std::atomic<std::uint64_t> seq{0};
    std::atomic<std::int64_t> received_ns{0};
    std::atomic<double> f[kFields];
  };
  static_assert(std::atomic<double>::is_always_lock_free);
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

  // Sample i into `out` if slot i still holds it, consistently.
  [[nodiscard]] bool read(std::uint64_t i, OdomSample& out) const noexcept;
  [[nodiscard]] bool read_stamp(std::uint64_t i, double& stamp_s) const noexcept;
  // One attempt of window(); false when the writer overtook it.
  [[nodiscard]] bool try_window(double t0_s, double t1_s, std::span<core::StampedPose> out,
                                std::size_t& n, ReadStatus& st) const noexcept;

  std::size_t mask_;
  std::unique_ptr<Slot[]> slots_;
  alignas(64) std::atomic<std::uint64_t> count_{0};  // samples pushed
  double newest_stamp_s_ = 0.0;                      // writer's own copy
};

// The odometry input's end: the only one that pushes.
class PoseWriter : public rt::ChannelEnd<PoseHistory> {
 public:
  using rt::ChannelEnd<PoseHistory>::ChannelEnd;
  [[nodiscard]] PushStatus push(const OdomSample& s) const noexcept { return state().push(s); }
};

// A reader's end (the mapper's, the control cycle's): reads only. The history
// has several readers: another() makes one more end, at configuration time.
class PoseReader : public rt::ChannelEnd<PoseHistory> {
 public:
  using rt::ChannelEnd<PoseHistory>::ChannelEnd;
  [[nodiscard]] ReadStatus latest(OdomSample& out) const noexcept { return state().latest(out); }
  [[nodiscard]] ReadStatus window(double t0_s, double t1_s, std::span<core::StampedPose> out,
                                  std::size_t& n) const noexcept {
    return state().window(t0_s, t1_s, out, n);
  }
  [[nodiscard]] ReadStatus at(double t_s, core::Pose3& out) const noexcept {
    return state().at(t_s, out);
  }
  [[nodiscard]] std::uint64_t pushed() const noexcept { return state().pushed(); }
  [[nodiscard]] PoseReader another() const { return PoseReader(shared()); }
};

// Configuration time: a history of `capacity` samples and its two ends.
[[nodiscard]] inline rt::Ends<PoseWriter, PoseReader> make_pose_history(std::size_t capacity) {
  auto h = std::make_shared<PoseHistory>(capacity);
  return {PoseWriter(h), PoseReader(h)};
}

}  // namespace ramp::app
