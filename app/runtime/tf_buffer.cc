#include "app/runtime/tf_buffer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "app/runtime/pose_provider.hpp"

namespace ramp::app {
namespace {

// tf2 accepts quaternions within float round trips of unit length and
// normalises them; farther off is a broken publisher, not rounding.
constexpr double kRotationTolerance = 1e-2;

core::Pose3 inverse(const core::Pose3& p) noexcept {
  const Eigen::Quaterniond q = p.rotation.conjugate();
  return {-(q * p.translation_m), q};
}

core::Pose3 lerp(const core::Pose3& a, const core::Pose3& b, double u) noexcept {
  return {a.translation_m + u * (b.translation_m - a.translation_m),
          a.rotation.slerp(u, b.rotation)};
}

}  // namespace

namespace {

// Indexed by the enums: what a counter is called and what an operator reads.
constexpr std::array<const char*, static_cast<std::size_t>(TfInsertVerdict::kCount)> kInsertNames{
    "accepted",     "empty_frame_id", "long_frame_id",  "same_frame",
    "non_finite",   "bad_rotation",   "second_parent",  "loop",
    "kind_changed", "out_of_order",   "too_many_frames"};

struct LookupName {
  const char* counter;
  const char* text;
};
constexpr std::array<LookupName, static_cast<std::size_t>(TfLookupStatus::kCount)> kLookupNames{{
    {"lookup_ok", "ok"},
    {"lookup_unknown_frame", "frame unknown to tf"},
    {"lookup_not_connected", "frame not connected to the target frame"},
    {"lookup_too_old", "stamp older than the tf history (tf.history_s)"},
    {"lookup_too_new", "stamp newer than the newest transform (tf.future_tolerance_s)"},
}};

}  // namespace

const char* tf_insert_verdict_name(TfInsertVerdict v) noexcept {
  const auto i = static_cast<std::size_t>(v);
  return i < kInsertNames.size() ? kInsertNames[i] : "?";
}

const char* tf_lookup_status_name(TfLookupStatus s) noexcept {
  const auto i = static_cast<std::size_t>(s);
  return i < kLookupNames.size() ? kLookupNames[i].text : "?";
}

const char* tf_lookup_counter_name(TfLookupStatus s) noexcept {
  const auto i = static_cast<std::size_t>(s);
  return i < kLookupNames.size() ? kLookupNames[i].counter : "lookup_unknown";
}

TfBuffer::TfBuffer(const TfParams& params, TfCounters& counters)
    : params_(params),
      samples_(static_cast<std::size_t>(params.max_frames) *
               static_cast<std::size_t>(params.edge_samples)),
      counters_(counters) {
  frames_.reserve(static_cast<std::size_t>(params.max_frames));
}

int TfBuffer::find(std::string_view id) const noexcept {
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (frames_[i].id() == id) return static_cast<int>(i);
  }
  return -1;
}

int TfBuffer::find_or_add(std::string_view id) noexcept {
  const int found = find(id);
  if (found >= 0 || frames_.size() == frames_.capacity()) return found;
  Frame& f = frames_.emplace_back();  // within the reserved capacity: no allocation
  std::memcpy(f.name.data(), id.data(), id.size());
  f.name_length = id.size();
  return static_cast<int>(frames_.size() - 1);
}

bool TfBuffer::is_ancestor(int ancestor, int frame) const noexcept {
  // The tree has no loop (attach refuses them), so this walk ends.
  for (int f = frame; f >= 0; f = frames_[static_cast<std::size_t>(f)].parent) {
    if (f == ancestor) return true;
  }
  return false;
}

TfInsertVerdict TfBuffer::check(const TfInput& in) const noexcept {
  if (in.parent.empty() || in.child.empty()) return TfInsertVerdict::kEmptyFrameId;
  if (in.parent.size() > kTfMaxFrameIdLength || in.child.size() > kTfMaxFrameIdLength) {
    return TfInsertVerdict::kLongFrameId;
  }
  if (in.parent == in.child) return TfInsertVerdict::kSameFrame;
  if (!std::isfinite(in.stamp_s) || !in.transform.translation_m.allFinite() ||
      !in.transform.rotation.coeffs().allFinite()) {
    return TfInsertVerdict::kNonFinite;
  }
  if (std::abs(in.transform.rotation.norm() - 1.0) > kRotationTolerance) {
    return TfInsertVerdict::kBadRotation;
  }
  return TfInsertVerdict::kAccepted;
}

TfInsertVerdict TfBuffer::attach(int child, int parent, bool is_static) noexcept {
  Frame& c = frames_[static_cast<std::size_t>(child)];
  if (c.parent == parent) {
    return c.is_static == is_static ? TfInsertVerdict::kAccepted : TfInsertVerdict::kKindChanged;
  }
  if (c.parent >= 0) return TfInsertVerdict::kSecondParent;
  if (is_ancestor(child, parent)) return TfInsertVerdict::kLoop;
  c.parent = parent;
  c.is_static = is_static;
  c.head = 0;
  c.count = 0;
  return TfInsertVerdict::kAccepted;
}

TfBuffer::Sample& TfBuffer::slot(int frame, std::size_t i) noexcept {
  const auto n = static_cast<std::size_t>(params_.edge_samples);
  const Frame& f = frames_[static_cast<std::size_t>(frame)];
  return samples_[static_cast<std::size_t>(frame) * n + (f.head + i) % n];
}

const TfBuffer::Sample& TfBuffer::slot(int frame, std::size_t i) const noexcept {
  const auto n = static_cast<std::size_t>(params_.edge_samples);
  const Frame& f = frames_[static_cast<std::size_t>(frame)];
  return samples_[static_cast<std::size_t>(frame) * n + (f.head + i) % n];
}

void TfBuffer::store(int child, double stamp_s, const core::Pose3& pose) noexcept {
  Frame& f = frames_[static_cast<std::size_t>(child)];
  const auto n = static_cast<std::size_t>(params_.edge_samples);
  if (f.is_static) {
    f.head = 0;
    f.count = 1;
  } else if (f.count > 0 && slot(child, f.count - 1).stamp_s == stamp_s) {
    // The same stamp again (a republished message): the newer value wins.
  } else if (f.count == n) {
    // Full: the oldest goes; counted when it was still inside history_s.
    if (stamp_s - slot(child, 0).stamp_s < params_.history_s) ++counters_.overwritten;
    f.head = (f.head + 1) % n;
  } else {
    ++f.count;
  }
  slot(child, f.count - 1) = Sample{stamp_s, pose};
}

TfInsertVerdict TfBuffer::insert(const TfInput& in, bool is_static) noexcept {
  TfInsertVerdict v = check(in);
  int parent = -1;
  int child = -1;
  if (v == TfInsertVerdict::kAccepted) {
    parent = find_or_add(in.parent);
    child = find_or_add(in.child);
    if (parent < 0 || child < 0) v = TfInsertVerdict::kTooManyFrames;
  }
  if (v == TfInsertVerdict::kAccepted) v = attach(child, parent, is_static);
  if (v == TfInsertVerdict::kAccepted && !is_static) {
    const Frame& c = frames_[static_cast<std::size_t>(child)];
    if (c.count > 0 && in.stamp_s < slot(child, c.count - 1).stamp_s) {
      v = TfInsertVerdict::kOutOfOrder;
    }
  }
  if (v == TfInsertVerdict::kAccepted) {
    store(child, in.stamp_s, {in.transform.translation_m, in.transform.rotation.normalized()});
  }
  ++counters_.insert[static_cast<std::size_t>(v)];
  return v;
}

int TfBuffer::common_ancestor(int a, int b) const noexcept {
  for (int f = a; f >= 0; f = frames_[static_cast<std::size_t>(f)].parent) {
    if (is_ancestor(f, b)) return f;
  }
  return -1;
}

double TfBuffer::latest_common_stamp(int from, int ancestor) const noexcept {
  double t = INFINITY;
  for (int f = from; f != ancestor; f = frames_[static_cast<std::size_t>(f)].parent) {
    const Frame& e = frames_[static_cast<std::size_t>(f)];
    if (!e.is_static && e.count > 0) t = std::min(t, slot(f, e.count - 1).stamp_s);
  }
  return t;
}

TfLookupStatus TfBuffer::edge_at(int child, double stamp_s, core::Pose3& out) const noexcept {
  const Frame& f = frames_[static_cast<std::size_t>(child)];
  if (f.count == 0) return TfLookupStatus::kNotConnected;  // a parent named, no sample yet
  if (f.is_static) {
    out = slot(child, 0).pose;
    return TfLookupStatus::kOk;
  }
  const Sample& newest = slot(child, f.count - 1);
  if (stamp_s >= newest.stamp_s) {
    if (stamp_s - newest.stamp_s > params_.future_tolerance_s) return TfLookupStatus::kTooNew;
    out = newest.pose;
    return TfLookupStatus::kOk;
  }
  const Sample& oldest = slot(child, 0);
  // Written so that a NaN stamp is too old too (never interpolated).
  if (!(stamp_s >= oldest.stamp_s) || newest.stamp_s - stamp_s > params_.history_s) {
    return TfLookupStatus::kTooOld;
  }
  // The first sample after stamp_s (there is one: stamp_s < newest).
  std::size_t lo = 0;
  std::size_t hi = f.count - 1;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (slot(child, mid).stamp_s > stamp_s) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  const Sample& b = slot(child, lo);
  const Sample& a = slot(child, lo - 1);
  out = lerp(a.pose, b.pose, (stamp_s - a.stamp_s) / (b.stamp_s - a.stamp_s));
  return TfLookupStatus::kOk;
}

TfLookupStatus TfBuffer::up_to(int from, int ancestor, double stamp_s,
                               core::Pose3& out) const noexcept {
  out = core::Pose3{};  // ancestor <- from, built edge by edge towards the ancestor
  for (int f = from; f != ancestor; f = frames_[static_cast<std::size_t>(f)].parent) {
    core::Pose3 edge;
    const TfLookupStatus s = edge_at(f, stamp_s, edge);
    if (s != TfLookupStatus::kOk) return s;
    out = compose(edge, out);
  }
  return TfLookupStatus::kOk;
}

TfLookupStatus TfBuffer::lookup(std::string_view target, std::string_view source, double stamp_s,
                                core::Pose3& out) noexcept {
  const int t = find(target);
  const int s = find(source);
  TfLookupStatus status = TfLookupStatus::kOk;
  const int a = s >= 0 && t >= 0 ? common_ancestor(s, t) : -1;
  if (s < 0) {
    status = TfLookupStatus::kUnknownFrame;
  } else if (a < 0) {
    status = TfLookupStatus::kNotConnected;
  } else {
    const double at =
        stamp_s != 0.0 ? stamp_s : std::min(latest_common_stamp(s, a), latest_common_stamp(t, a));
    core::Pose3 a_from_s;
    core::Pose3 a_from_t;
    status = up_to(s, a, at, a_from_s);
    if (status == TfLookupStatus::kOk) status = up_to(t, a, at, a_from_t);
    if (status == TfLookupStatus::kOk) out = compose(inverse(a_from_t), a_from_s);
  }
  ++counters_.lookup[static_cast<std::size_t>(status)];
  return status;
}

}  // namespace ramp::app
