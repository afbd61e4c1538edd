// The pose history: ordering, lookup by time, interpolation, wrap-around, and
// one writer against two readers (run under TSan: label tsan).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>
#include <thread>

#include "app/runtime/pose_history.hpp"
#include "app/runtime/pose_provider.hpp"
#include "ramp/rt/allocation_counter.hpp"

namespace ramp::app {
namespace {

// A robot driving along x at 1 m/s, yawing at 0.1 rad/s: every field is a
// known function of the stamp, so a reader can check a sample is not torn.
OdomSample sample_at(double t_s) {
  OdomSample s;
  s.stamp_s = t_s;
  s.received_ns = static_cast<std::int64_t>(t_s * 1e9);
  s.pose = planar_pose(t_s, 2.0 * t_s, 0.1 * t_s);
  s.vx_mps = 1.0;
  s.wz_radps = 0.1;
  return s;
}

bool consistent(const core::StampedPose& p) {
  const double t = p.stamp_s;
  return std::abs(p.pose.translation_m.x() - t) < 1e-9 &&
         std::abs(p.pose.translation_m.y() - 2.0 * t) < 1e-9 &&
         std::abs(yaw_of(p.pose) - std::remainder(0.1 * t, 2 * std::numbers::pi)) < 1e-9;
}

TEST(PoseHistory, EmptyThenLatest) {
  PoseHistory h(8);
  OdomSample s;
  EXPECT_EQ(h.latest(s), ReadStatus::kEmpty);
  ASSERT_EQ(h.push(sample_at(1.0)), PushStatus::kOk);
  ASSERT_EQ(h.push(sample_at(1.1)), PushStatus::kOk);
  ASSERT_EQ(h.latest(s), ReadStatus::kOk);
  EXPECT_DOUBLE_EQ(s.stamp_s, 1.1);
  EXPECT_DOUBLE_EQ(s.vx_mps, 1.0);
  EXPECT_EQ(s.received_ns, 1'100'000'000);
}

TEST(PoseHistory, RejectsBackwardsRepeatedAndNonFiniteSamples) {
  PoseHistory h(8);
  ASSERT_EQ(h.push(sample_at(2.0)), PushStatus::kOk);
  EXPECT_EQ(h.push(sample_at(1.0)), PushStatus::kBackwards);
  EXPECT_EQ(h.push(sample_at(2.0)), PushStatus::kBackwards);
  OdomSample bad = sample_at(3.0);
  bad.pose.translation_m.x() = NAN;
  EXPECT_EQ(h.push(bad), PushStatus::kNonFinite);
  bad = sample_at(3.0);
  bad.wz_radps = INFINITY;
  EXPECT_EQ(h.push(bad), PushStatus::kNonFinite);
  EXPECT_EQ(h.pushed(), 1u);
}

TEST(PoseHistory, InterpolatesBetweenSamplesAndClampsOutside) {
  PoseHistory h(16);
  for (int i = 0; i < 10; ++i) ASSERT_EQ(h.push(sample_at(0.1 * i)), PushStatus::kOk);
  core::Pose3 p;
  ASSERT_EQ(h.at(0.25, p), ReadStatus::kOk);
  EXPECT_NEAR(p.translation_m.x(), 0.25, 1e-9);
  EXPECT_NEAR(p.translation_m.y(), 0.5, 1e-9);
  EXPECT_NEAR(yaw_of(p), 0.025, 1e-9);
  EXPECT_EQ(h.at(-1.0, p), ReadStatus::kBefore);
  EXPECT_NEAR(p.translation_m.x(), 0.0, 1e-12);
  EXPECT_EQ(h.at(5.0, p), ReadStatus::kAfter);
  EXPECT_NEAR(p.translation_m.x(), 0.9, 1e-9);
}

TEST(PoseHistory, WindowCoversTheSpanWithOneSampleEitherSide) {
  PoseHistory h(16);
  for (int i = 0; i < 10; ++i) ASSERT_EQ(h.push(sample_at(0.1 * i)), PushStatus::kOk);
  core::StampedPose out[16];
  std::size_t n = 0;
  ASSERT_EQ(h.window(0.25, 0.55, out, n), ReadStatus::kOk);
  ASSERT_EQ(n, 5u);  // 0.2 .. 0.6
  EXPECT_NEAR(out[0].stamp_s, 0.2, 1e-12);
  EXPECT_NEAR(out[n - 1].stamp_s, 0.6, 1e-12);
  EXPECT_EQ(h.window(0.85, 1.5, out, n), ReadStatus::kAfter);
  EXPECT_EQ(n, 2u);
  // A too-small output keeps the oldest part.
  ASSERT_EQ(h.window(0.0, 0.9, std::span<core::StampedPose>(out, 3), n), ReadStatus::kAfter);
  EXPECT_EQ(n, 3u);
}

TEST(PoseHistory, WrapsAroundKeepingTheNewestSamples) {
  PoseHistory h(8);  // 7 readable: one slot is always the writer's next
  for (int i = 0; i < 100; ++i) ASSERT_EQ(h.push(sample_at(0.01 * i)), PushStatus::kOk);
  core::StampedPose out[16];
  std::size_t n = 0;
  EXPECT_EQ(h.window(0.0, 0.99, out, n), ReadStatus::kBefore);
  ASSERT_EQ(n, 7u);
  EXPECT_NEAR(out[0].stamp_s, 0.93, 1e-12);
  for (std::size_t i = 0; i < n; ++i) EXPECT_TRUE(consistent(out[i]));
}

TEST(PoseHistory, ReadsAndWritesDoNotAllocate) {
#if !RAMP_COUNTS_ALLOCATIONS
  GTEST_SKIP() << "allocation counter not linked (TSan build)";
#else
  PoseHistory h(64);
  core::StampedPose out[8];
  std::size_t n = 0;
  core::Pose3 p;
  OdomSample s;
  const rt::AllocationScope scope;
  for (int i = 0; i < 200; ++i) {
    (void)h.push(sample_at(0.01 * i));
    (void)h.window(0.01 * i - 0.03, 0.01 * i, out, n);
    (void)h.at(0.01 * i - 0.005, p);
    (void)h.latest(s);
  }
  EXPECT_EQ(scope.count(), 0u);
#endif
}

// One writer, two readers (the mapper's window and the control cycle's
// latest) on a small ring so the writer laps the readers often. Every sample
// a reader gets must be whole; stamps must increase. Deterministic content,
// no timing assertions.
TEST(PoseHistory, OneWriterTwoReadersNeverSeeATornSample) {
  PoseHistory h(16);
  constexpr int kSamples = 200'000;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> torn{0}, got{0};
  std::thread writer([&] {
    for (int i = 1; i <= kSamples; ++i) (void)h.push(sample_at(1e-3 * i));
    done.store(true, std::memory_order_release);
  });
  std::thread latest_reader([&] {
    double last = -1.0;
    OdomSample s;
    while (!done.load(std::memory_order_acquire)) {
      if (h.latest(s) != ReadStatus::kOk) continue;
      const core::StampedPose p{s.stamp_s, s.pose};
      if (!consistent(p) || s.stamp_s < last) torn.fetch_add(1);
      last = s.stamp_s;
      got.fetch_add(1, std::memory_order_relaxed);
    }
  });
  std::thread window_reader([&] {
    core::StampedPose out[8];
    std::size_t n = 0;
    for (int k = 0; !done.load(std::memory_order_acquire); ++k) {
      const double t = 1e-3 * (k % kSamples);
      const ReadStatus st = h.window(t, t + 0.003, out, n);
      if (st == ReadStatus::kContended) continue;
      for (std::size_t i = 0; i < n; ++i) {
        if (!consistent(out[i]) || (i > 0 && out[i].stamp_s <= out[i - 1].stamp_s)) {
          torn.fetch_add(1);
        }
      }
      got.fetch_add(1, std::memory_order_relaxed);
    }
  });
  writer.join();
  latest_reader.join();
  window_reader.join();
  EXPECT_EQ(torn.load(), 0u);
  OdomSample s;
  ASSERT_EQ(h.latest(s), ReadStatus::kOk);
  EXPECT_NEAR(s.stamp_s, 1e-3 * kSamples, 1e-9);
}

}  // namespace
}  // namespace ramp::app
