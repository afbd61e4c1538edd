#include "app/runtime/pose_history.hpp"

#include <bit>
#include <cmath>

namespace ramp::app {
namespace {

constexpr std::memory_order kRelaxed = std::memory_order_relaxed;

bool finite(const OdomSample& s) noexcept {
  return std::isfinite(s.stamp_s) && s.pose.translation_m.allFinite() &&
         s.pose.rotation.coeffs().allFinite() && std::isfinite(s.vx_mps) &&
         std::isfinite(s.vy_mps) && std::isfinite(s.wz_radps);
}

}  // namespace

PoseHistory::PoseHistory(std::size_t capacity)
    : mask_(std::bit_ceil(capacity < 4 ? std::size_t{4} : capacity) - 1),
      slots_(std::make_unique<Slot[]>(mask_ + 1)) {}

PushStatus PoseHistory::push(const OdomSample& s) noexcept {
  if (!finite(s)) return PushStatus::kNonFinite;
  const std::uint64_t i = count_.load(kRelaxed);
  if (i > 0 && !(s.stamp_s > newest_stamp_s_)) return PushStatus::kBackwards;
  Slot& slot = slots_[i & mask_];
  // Seqlock write (Boehm, "Can seqlocks get along with programming language
  // memory models?"): odd sequence, release fence, relaxed fields, even
  // sequence with release.
  slot.seq.store(2 * i + 1, kRelaxed);
  std::atomic_thread_fence(std::memory_order_release);
  const auto& t = s.pose.translation_m;
  const auto& q = s.pose.rotation;
  const double v[kFields] = {s.stamp_s, t.x(), t.y(),    t.z(),    q.x(),     q.y(),
                             q.z(),     q.w(), s.vx_mps, s.vy_mps, s.wz_radps};
  for (int k = 0; k < kFields; ++k) slot.f[k].store(v[k], kRelaxed);
  slot.received_ns.store(s.received_ns, kRelaxed);
  slot.seq.store(2 * i + 2, std::memory_order_release);
  count_.store(i + 1, std::memory_order_release);
  newest_stamp_s_ = s.stamp_s;
  return PushStatus::kOk;
}

bool PoseHistory::read(std::uint64_t i, OdomSample& out) const noexcept {
  const Slot& slot = slots_[i & mask_];
  const std::uint64_t want = 2 * i + 2;
  if (slot.seq.load(std::memory_order_acquire) != want) return false;
  double v[kFields];
  for (int k = 0; k < kFields; ++k) v[k] = slot.f[k].load(kRelaxed);
  const std::int64_t rx = slot.received_ns.load(kRelaxed);
  std::atomic_thread_fence(std::memory_order_acquire);
  if (slot.seq.load(kRelaxed) != want) return false;
  out.stamp_s = v[0];
  out.pose.translation_m = {v[1], v[2], v[3]};
  out.pose.rotation = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);
  out.vx_mps = v[8];
  out.vy_mps = v[9];
  out.wz_radps = v[10];
  out.received_ns = rx;
  return true;
}

bool PoseHistory::read_stamp(std::uint64_t i, double& stamp_s) const noexcept {
  const Slot& slot = slots_[i & mask_];
  const std::uint64_t want = 2 * i + 2;
  if (slot.seq.load(std::memory_order_acquire) != want) return false;
  stamp_s = slot.f[0].load(kRelaxed);
  std::atomic_thread_fence(std::memory_order_acquire);
  return slot.seq.load(kRelaxed) == want;
}

ReadStatus PoseHistory::latest(OdomSample& out) const noexcept {
  for (int attempt = 0; attempt < 3; ++attempt) {
    const std::uint64_t n = count_.load(std::memory_order_acquire);
    if (n == 0) return ReadStatus::kEmpty;
    if (read(n - 1, out)) return ReadStatus::kOk;
  }
  return ReadStatus::kContended;
}

bool PoseHistory::try_window(double t0_s, double t1_s, std::span<core::StampedPose> out,
                             std::size_t& n, ReadStatus& st) const noexcept {
  n = 0;
  const std::uint64_t count = count_.load(std::memory_order_acquire);
  if (count == 0) {
    st = ReadStatus::kEmpty;
    return true;
  }
  // The slot of index `count` is the next one written: keep clear of it.
  const std::uint64_t newest = count - 1;
  const std::uint64_t oldest = count > mask_ ? count - mask_ : 0;
  double stamp = 0.0;
  if (!read_stamp(oldest, stamp)) return false;
  std::uint64_t start = oldest;
  st = ReadStatus::kOk;
  if (stamp > t0_s) {
    st = ReadStatus::kBefore;
  } else {
    // Largest index with stamp <= t0_s: O(log capacity) validated reads.
    std::uint64_t lo = oldest, hi = newest;
    while (lo < hi) {
      const std::uint64_t mid = lo + (hi - lo + 1) / 2;
      if (!read_stamp(mid, stamp)) return false;
      if (stamp <= t0_s) {
        lo = mid;
      } else {
        hi = mid - 1;
      }
    }
    start = lo;
  }
  OdomSample s;
  for (std::uint64_t i = start; i <= newest && n < out.size(); ++i) {
    if (!read(i, s)) return false;
    out[n++] = {s.stamp_s, s.pose};
    if (s.stamp_s >= t1_s) return true;
  }
  if (st == ReadStatus::kOk && n > 0 && out[n - 1].stamp_s < t1_s) st = ReadStatus::kAfter;
  return true;
}

ReadStatus PoseHistory::window(double t0_s, double t1_s, std::span<core::StampedPose> out,
                               std::size_t& n) const noexcept {
  ReadStatus st = ReadStatus::kContended;
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (try_window(t0_s, t1_s, out, n, st)) return st;
  }
  n = 0;
  return ReadStatus::kContended;
}

ReadStatus PoseHistory::at(double t_s, core::Pose3& out) const noexcept {
  core::StampedPose two[2];
  std::size_t n = 0;
  const ReadStatus st = window(t_s, t_s, two, n);
  if (n == 0) return st == ReadStatus::kOk ? ReadStatus::kEmpty : st;
  if (n == 1 || !(two[1].stamp_s > two[0].stamp_s)) {
    out = two[0].pose;
    return st;
  }
  const double a = (t_s - two[0].stamp_s) / (two[1].stamp_s - two[0].stamp_s);
  out.translation_m = (1.0 - a) * two[0].pose.translation_m + a * two[1].pose.translation_m;
  out.rotation = two[0].pose.rotation.slerp(a, two[1].pose.rotation);
  return st;
}

}  // namespace ramp::app
