// The transform tree of a ROS 2 system (/tf and /tf_static), as tf2 keeps it:
// each frame has at most one parent; a static edge holds one transform
// forever, a dynamic edge a time-ordered history of its recent samples. A
// lookup of target <- source at a stamp walks both frames up to their common
// ancestor and composes the edges there, each one interpolated (translation
// lerp, rotation slerp) between the samples around the stamp.
//
// Pure code: no I/O, no clock, no DDS. Every frame and every sample slot is
// allocated by the constructor; insert and lookup neither allocate nor lock.
// Threading: one thread inserts and looks up (the DDS input thread); the
// counters are atomics any thread may read.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "app/config/tf_params.hpp"
#include "ramp/core/types.hpp"
#include "ramp/rt/counter.hpp"

namespace ramp::app {

// Why a transform was not taken into the tree.
enum class TfInsertVerdict : std::uint8_t {
  kAccepted = 0,
  kEmptyFrameId,   // parent or child frame id ""
  kLongFrameId,    // longer than kTfMaxFrameIdLength
  kSameFrame,      // parent and child are the same frame
  kNonFinite,      // NaN or inf in the stamp, translation or rotation
  kBadRotation,    // quaternion far from unit length (near ones are normalised)
  kSecondParent,   // the child already has another parent
  kLoop,           // the child is an ancestor of the parent
  kKindChanged,    // a static edge sent as dynamic, or the other way round
  kOutOfOrder,     // a dynamic sample older than the edge's newest
  kTooManyFrames,  // tf.max_frames frames are known already
  kCount,
};
const char* tf_insert_verdict_name(TfInsertVerdict v) noexcept;

// Why a lookup found no transform.
enum class TfLookupStatus : std::uint8_t {
  kOk = 0,
  kUnknownFrame,  // the source frame was never heard of
  kNotConnected,  // the source and target frames have no common ancestor
  kTooOld,        // the stamp is older than an edge's history
  kTooNew,        // newer than an edge's newest sample plus tf.future_tolerance_s
  kCount,
};
const char* tf_lookup_status_name(TfLookupStatus s) noexcept;
// The same as a counter name ("lookup_ok", "lookup_unknown_frame", ...).
const char* tf_lookup_counter_name(TfLookupStatus s) noexcept;

inline constexpr std::size_t kTfMaxFrameIdLength = 63;

// One geometry_msgs/TransformStamped: child frame in parent frame.
struct TfInput {
  std::string_view parent;
  std::string_view child;
  double stamp_s = 0.0;
  core::Pose3 transform;
};

struct TfCounters {
  static constexpr std::size_t kInsert = static_cast<std::size_t>(TfInsertVerdict::kCount);
  static constexpr std::size_t kLookup = static_cast<std::size_t>(TfLookupStatus::kCount);
  std::array<rt::Counter, kInsert> insert{};
  std::array<rt::Counter, kLookup> lookup{};
  rt::Counter overwritten;  // samples dropped before history_s because the edge was full

  template <class V>
  void visit(V& v) const {
    for (std::size_t i = 0; i < kInsert; ++i) {
      v.counter(tf_insert_verdict_name(static_cast<TfInsertVerdict>(i)), insert[i], "transforms",
                "transforms from /tf and /tf_static by verdict");
    }
    for (std::size_t i = 0; i < kLookup; ++i) {
      v.counter(tf_lookup_counter_name(static_cast<TfLookupStatus>(i)), lookup[i], "lookups",
                "transform lookups (goals into odom) by result");
    }
    v.counter("overwritten", overwritten, "samples",
              "dynamic samples dropped younger than tf.history_s (raise tf.edge_samples)");
  }
};

class TfBuffer {
 public:
  // Configuration time: allocates tf.max_frames frames of tf.edge_samples
  // samples each. `counters` (kept by the owner, e.g. the input gate's
  // status) outlives the buffer.
  TfBuffer(const TfParams& params, TfCounters& counters);

  // Validates and inserts one transform (static: kept forever).
  TfInsertVerdict insert(const TfInput& in, bool is_static) noexcept;

  // target <- source at stamp_s (0: the latest time every edge of the chain
  // has, as tf2 does); `out` maps source coordinates into target coordinates.
  TfLookupStatus lookup(std::string_view target, std::string_view source, double stamp_s,
                        core::Pose3& out) noexcept;

  [[nodiscard]] const TfCounters& counters() const noexcept { return counters_; }

 private:
  struct Sample {
    double stamp_s = 0.0;
    core::Pose3 pose;
  };
  struct Frame {
    std::array<char, kTfMaxFrameIdLength + 1> name{};
    std::size_t name_length = 0;
    int parent = -1;  // -1: a root (or not yet attached)
    bool is_static = false;
    std::size_t head = 0;   // slot of the oldest sample
    std::size_t count = 0;  // samples kept (a static edge: 1)
    [[nodiscard]] std::string_view id() const noexcept { return {name.data(), name_length}; }
  };

  [[nodiscard]] int find(std::string_view id) const noexcept;
  int find_or_add(std::string_view id) noexcept;
  [[nodiscard]] bool is_ancestor(int ancestor, int frame) const noexcept;
  TfInsertVerdict check(const TfInput& in) const noexcept;
  TfInsertVerdict attach(int child, int parent, bool is_static) noexcept;
  void store(int child, double stamp_s, const core::Pose3& pose) noexcept;
  [[nodiscard]] Sample& slot(int frame, std::size_t i) noexcept;
  [[nodiscard]] const Sample& slot(int frame, std::size_t i) const noexcept;
  [[nodiscard]] int common_ancestor(int a, int b) const noexcept;
  [[nodiscard]] double latest_common_stamp(int from, int ancestor) const noexcept;
  TfLookupStatus edge_at(int child, double stamp_s, core::Pose3& out) const noexcept;
  TfLookupStatus up_to(int from, int ancestor, double stamp_s, core::Pose3& out) const noexcept;

  TfParams params_;
  std::vector<Frame> frames_;    // reserved to max_frames, never grows past it
  std::vector<Sample> samples_;  // edge_samples slots per frame
  TfCounters& counters_;
};

}  // namespace ramp::app
