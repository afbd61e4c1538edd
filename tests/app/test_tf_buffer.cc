// The transform tree: chains through a common ancestor, interpolation,
// static and dynamic edges mixed, the latest-common-time lookup, every
// refusal of an insert and of a lookup, and no allocation after construction.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "app/runtime/tf_buffer.hpp"
#include "ramp/rt/allocation_counter.hpp"

namespace ramp::app {
namespace {

core::Pose3 pose(double x, double y, double z, double yaw_rad) {
  return {Eigen::Vector3d(x, y, z),
          Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()))};
}

TfInput tf(std::string_view parent, std::string_view child, double t_s, const core::Pose3& p) {
  return {parent, child, t_s, p};
}

TfParams small_params() {
  TfParams p;
  p.history_s = 5.0;
  p.future_tolerance_s = 0.1;
  p.max_frames = 8;
  p.edge_samples = 16;
  return p;
}

Eigen::Vector3d apply(const core::Pose3& p, const Eigen::Vector3d& v) {
  return p.translation_m + p.rotation * v;
}

TEST(TfBuffer, StaticChainMapsAPointThroughEveryEdge) {
  TfCounters b_counts;
  TfBuffer b(small_params(), b_counts);
  // map -> odom: 10 m along x, turned 90 deg; odom -> base_link: 1 m along y.
  ASSERT_EQ(b.insert(tf("map", "odom", 0.0, pose(10, 0, 0, std::numbers::pi / 2)), true),
            TfInsertVerdict::kAccepted);
  ASSERT_EQ(b.insert(tf("odom", "base_link", 0.0, pose(0, 1, 0, 0)), true),
            TfInsertVerdict::kAccepted);
  core::Pose3 odom_from_map;
  ASSERT_EQ(b.lookup("odom", "map", 0.0, odom_from_map), TfLookupStatus::kOk);
  // The map origin is at (10, 0) in map; in odom (turned +90 deg at (10, 0)) it is
  // 10 m behind odom's origin along odom's y axis: (0, 10).
  const Eigen::Vector3d origin = apply(odom_from_map, Eigen::Vector3d(0, 0, 0));
  EXPECT_NEAR(origin.x(), 0.0, 1e-12);
  EXPECT_NEAR(origin.y(), 10.0, 1e-12);
  // A sibling lookup through the common ancestor: base_link <- map.
  core::Pose3 base_from_map;
  ASSERT_EQ(b.lookup("base_link", "map", 0.0, base_from_map), TfLookupStatus::kOk);
  const Eigen::Vector3d in_base = apply(base_from_map, Eigen::Vector3d(0, 0, 0));
  EXPECT_NEAR(in_base.x(), 0.0, 1e-12);
  EXPECT_NEAR(in_base.y(), 9.0, 1e-12);
  // And back: map <- base_link is its inverse.
  core::Pose3 map_from_base;
  ASSERT_EQ(b.lookup("map", "base_link", 0.0, map_from_base), TfLookupStatus::kOk);
  const Eigen::Vector3d round = apply(map_from_base, in_base);
  EXPECT_NEAR(round.norm(), 0.0, 1e-12);
}

TEST(TfBuffer, SiblingsMeetAtTheirCommonAncestor) {
  TfCounters b_counts;
  TfBuffer b(small_params(), b_counts);
  ASSERT_EQ(b.insert(tf("odom", "base_link", 0.0, pose(2, 0, 0, 0)), true),
            TfInsertVerdict::kAccepted);
  ASSERT_EQ(b.insert(tf("base_link", "velodyne", 0.0, pose(0.5, 0, 1, 0)), true),
            TfInsertVerdict::kAccepted);
  ASSERT_EQ(b.insert(tf("base_link", "camera", 0.0, pose(0, 0.3, 0, std::numbers::pi)), true),
            TfInsertVerdict::kAccepted);
  core::Pose3 cam_from_lidar;
  ASSERT_EQ(b.lookup("camera", "velodyne", 0.0, cam_from_lidar), TfLookupStatus::kOk);
  // velodyne's origin in base_link is (0.5, 0, 1); camera sits at (0, 0.3, 0) turned 180 deg.
  const Eigen::Vector3d p = apply(cam_from_lidar, Eigen::Vector3d::Zero());
  EXPECT_NEAR(p.x(), -0.5, 1e-12);
  EXPECT_NEAR(p.y(), 0.3, 1e-12);
  EXPECT_NEAR(p.z(), 1.0, 1e-12);
}

TEST(TfBuffer, InterpolatesTranslationAndRotationBetweenSamples) {
  TfCounters b_counts;
  TfBuffer b(small_params(), b_counts);
  ASSERT_EQ(b.insert(tf("map", "odom", 100.0, pose(0, 0, 0, 0)), false),
            TfInsertVerdict::kAccepted);
  ASSERT_EQ(b.insert(tf("map", "odom", 101.0, pose(4, 2, 0, 1.0)), false),
            TfInsertVerdict::kAccepted);
  core::Pose3 map_from_odom;
  ASSERT_EQ(b.lookup("map", "odom", 100.25, map_from_odom), TfLookupStatus::kOk);
  EXPECT_NEAR(map_from_odom.translation_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(map_from_odom.translation_m.y(), 0.5, 1e-12);
  const Eigen::AngleAxisd aa(map_from_odom.rotation);
  EXPECT_NEAR(aa.angle() * aa.axis().z(), 0.25, 1e-12);
  // Exactly on a sample, and the latest (stamp 0).
  ASSERT_EQ(b.lookup("map", "odom", 100.0, map_from_odom), TfLookupStatus::kOk);
  EXPECT_NEAR(map_from_odom.translation_m.x(), 0.0, 1e-12);
  ASSERT_EQ(b.lookup("map", "odom", 0.0, map_from_odom), TfLookupStatus::kOk);
  EXPECT_NEAR(map_from_odom.translation_m.x(), 4.0, 1e-12);
}

TEST(TfBuffer, StaticAndDynamicEdgesMixInOneChain) {
  TfCounters b_counts;
  TfBuffer b(small_params(), b_counts);
  // map -> odom dynamic (a localiser), odom -> base_link dynamic, base_link ->
  // velodyne static.
  ASSERT_EQ(b.insert(tf("base_link", "velodyne", 0.0, pose(0, 0, 1, 0)), true),
            TfInsertVerdict::kAccepted);
  for (int i = 0; i <= 10; ++i) {
    const double t = 50.0 + 0.1 * i;
    ASSERT_EQ(b.insert(tf("map", "odom", t, pose(1.0 * i, 0, 0, 0)), false),
              TfInsertVerdict::kAccepted);
  }
  for (int i = 0; i <= 5; ++i) {
    const double t = 50.0 + 0.2 * i;
    ASSERT_EQ(b.insert(tf("odom", "base_link", t, pose(0, 2.0 * i, 0, 0)), false),
              TfInsertVerdict::kAccepted);
  }
  core::Pose3 map_from_lidar;
  ASSERT_EQ(b.lookup("map", "velodyne", 50.3, map_from_lidar), TfLookupStatus::kOk);
  // map->odom at 50.3: x 3; odom->base_link at 50.3: y 3 (between 2 and 4); lidar z 1.
  EXPECT_NEAR(map_from_lidar.translation_m.x(), 3.0, 1e-9);
  EXPECT_NEAR(map_from_lidar.translation_m.y(), 3.0, 1e-9);
  EXPECT_NEAR(map_from_lidar.translation_m.z(), 1.0, 1e-12);
}

TEST(TfBuffer, LatestIsTheNewestTimeEveryEdgeOfTheChainHas) {
  TfCounters b_counts;
  TfBuffer b(small_params(), b_counts);
  ASSERT_EQ(b.insert(tf("map", "odom", 10.0, pose(0, 0, 0, 0)), false), TfInsertVerdict::kAccepted);
  ASSERT_EQ(b.insert(tf("map", "odom", 12.0, pose(2, 0, 0, 0)), false), TfInsertVerdict::kAccepted);
  ASSERT_EQ(b.insert(tf("odom", "base_link", 10.0, pose(0, 0, 0, 0)), false),
            TfInsertVerdict::kAccepted);
  ASSERT_EQ(b.insert(tf("odom", "base_link", 11.0, pose(0, 1, 0, 0)), false),
            TfInsertVerdict::kAccepted);
  core::Pose3 map_from_base;
  ASSERT_EQ(b.lookup("map", "base_link", 0.0, map_from_base), TfLookupStatus::kOk);
  // At 11 s: map->odom x 1 (interpolated), odom->base_link y 1 (its newest).
  EXPECT_NEAR(map_from_base.translation_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(map_from_base.translation_m.y(), 1.0, 1e-12);
}

TEST(TfBuffer, LookupRefusalsNameTheReason) {
  TfCounters b_counts;
  TfBuffer b(small_params(), b_counts);
  ASSERT_EQ(b.insert(tf("map", "odom", 20.0, pose(0, 0, 0, 0)), false), TfInsertVerdict::kAccepted);
  ASSERT_EQ(b.insert(tf("map", "odom", 21.0, pose(1, 0, 0, 0)), false), TfInsertVerdict::kAccepted);
  ASSERT_EQ(b.insert(tf("earth", "utm", 0.0, pose(0, 0, 0, 0)), true), TfInsertVerdict::kAccepted);
  core::Pose3 out;
  EXPECT_EQ(b.lookup("odom", "nowhere", 0.0, out), TfLookupStatus::kUnknownFrame);
  EXPECT_EQ(b.lookup("odom", "utm", 0.0, out), TfLookupStatus::kNotConnected);
  EXPECT_EQ(b.lookup("nowhere", "map", 0.0, out), TfLookupStatus::kNotConnected);
  EXPECT_EQ(b.lookup("odom", "map", 19.9, out), TfLookupStatus::kTooOld);
  EXPECT_EQ(b.lookup("odom", "map", 21.2, out), TfLookupStatus::kTooNew);
  EXPECT_EQ(b.lookup("odom", "map", NAN, out), TfLookupStatus::kTooOld);
  // Within the future tolerance: the newest transform.
  ASSERT_EQ(b.lookup("map", "odom", 21.05, out), TfLookupStatus::kOk);
  EXPECT_NEAR(out.translation_m.x(), 1.0, 1e-12);
  const TfCounters& c = b.counters();
  EXPECT_EQ(c.lookup[static_cast<std::size_t>(TfLookupStatus::kUnknownFrame)].load(), 1u);
  EXPECT_EQ(c.lookup[static_cast<std::size_t>(TfLookupStatus::kNotConnected)].load(), 2u);
  EXPECT_EQ(c.lookup[static_cast<std::size_t>(TfLookupStatus::kTooOld)].load(), 2u);
  EXPECT_EQ(c.lookup[static_cast<std::size_t>(TfLookupStatus::kTooNew)].load(), 1u);
  EXPECT_EQ(c.lookup[static_cast<std::size_t>(TfLookupStatus::kOk)].load(), 1u);
}

TEST(TfBuffer, HistoryIsBoundedInTimeAndInSamples) {
  TfParams p = small_params();
  p.edge_samples = 4;
  TfCounters b_counts;
  TfBuffer b(p, b_counts);
  for (int i = 0; i < 8; ++i) {
    ASSERT_EQ(b.insert(tf("map", "odom", 1.0 * i, pose(i, 0, 0, 0)), false),
              TfInsertVerdict::kAccepted);
  }
  core::Pose3 out;
  // Four samples kept (4..7 s): 3.5 s has gone, though within history_s.
  EXPECT_EQ(b.lookup("map", "odom", 3.5, out), TfLookupStatus::kTooOld);
  ASSERT_EQ(b.lookup("map", "odom", 4.5, out), TfLookupStatus::kOk);
  EXPECT_NEAR(out.translation_m.x(), 4.5, 1e-12);
  EXPECT_EQ(b.counters().overwritten.load(), 4u);
  // Time bound: samples 10 s apart, history_s 5: the older one is out of reach.
  TfCounters t_counts;
  TfBuffer t(small_params(), t_counts);
  ASSERT_EQ(t.insert(tf("map", "odom", 0.0, pose(0, 0, 0, 0)), false), TfInsertVerdict::kAccepted);
  ASSERT_EQ(t.insert(tf("map", "odom", 10.0, pose(1, 0, 0, 0)), false), TfInsertVerdict::kAccepted);
  EXPECT_EQ(t.lookup("map", "odom", 4.0, out), TfLookupStatus::kTooOld);
  EXPECT_EQ(t.lookup("map", "odom", 6.0, out), TfLookupStatus::kOk);
}

TEST(TfBuffer, InsertRefusalsAreCountedByReason) {
  TfParams p = small_params();
  p.max_frames = 4;
  TfCounters b_counts;
  TfBuffer b(p, b_counts);
  const core::Pose3 id = pose(0, 0, 0, 0);
  ASSERT_EQ(b.insert(tf("map", "odom", 1.0, id), false), TfInsertVerdict::kAccepted);
  ASSERT_EQ(b.insert(tf("odom", "base_link", 1.0, id), false), TfInsertVerdict::kAccepted);
  EXPECT_EQ(b.insert(tf("", "odom", 1.0, id), false), TfInsertVerdict::kEmptyFrameId);
  EXPECT_EQ(b.insert(tf("map", "", 1.0, id), false), TfInsertVerdict::kEmptyFrameId);
  const std::string long_id(kTfMaxFrameIdLength + 1, 'f');
  EXPECT_EQ(b.insert(tf("map", long_id, 1.0, id), false), TfInsertVerdict::kLongFrameId);
  EXPECT_EQ(b.insert(tf("odom", "odom", 1.0, id), false), TfInsertVerdict::kSameFrame);
  core::Pose3 nan = id;
  nan.translation_m.x() = NAN;
  EXPECT_EQ(b.insert(tf("map", "odom", 2.0, nan), false), TfInsertVerdict::kNonFinite);
  EXPECT_EQ(b.insert(tf("map", "odom", INFINITY, id), false), TfInsertVerdict::kNonFinite);
  core::Pose3 skewed = id;
  skewed.rotation = Eigen::Quaterniond(1.5, 0, 0, 0);
  EXPECT_EQ(b.insert(tf("map", "odom", 2.0, skewed), false), TfInsertVerdict::kBadRotation);
  EXPECT_EQ(b.insert(tf("world", "odom", 2.0, id), false), TfInsertVerdict::kSecondParent);
  EXPECT_EQ(b.insert(tf("base_link", "map", 2.0, id), false), TfInsertVerdict::kLoop);
  EXPECT_EQ(b.insert(tf("map", "odom", 2.0, id), true), TfInsertVerdict::kKindChanged);
  EXPECT_EQ(b.insert(tf("map", "odom", 0.5, id), false), TfInsertVerdict::kOutOfOrder);
  // "world" was added by the second-parent attempt: frame 4 of 4.
  EXPECT_EQ(b.insert(tf("base_link", "wheel", 2.0, id), false), TfInsertVerdict::kTooManyFrames);
  const TfCounters& c = b.counters();
  EXPECT_EQ(c.insert[static_cast<std::size_t>(TfInsertVerdict::kAccepted)].load(), 2u);
  EXPECT_EQ(c.insert[static_cast<std::size_t>(TfInsertVerdict::kEmptyFrameId)].load(), 2u);
  EXPECT_EQ(c.insert[static_cast<std::size_t>(TfInsertVerdict::kNonFinite)].load(), 2u);
  for (auto v :
       {TfInsertVerdict::kLongFrameId, TfInsertVerdict::kSameFrame, TfInsertVerdict::kBadRotation,
        TfInsertVerdict::kSecondParent, TfInsertVerdict::kLoop, TfInsertVerdict::kKindChanged,
        TfInsertVerdict::kOutOfOrder, TfInsertVerdict::kTooManyFrames}) {
    EXPECT_EQ(c.insert[static_cast<std::size_t>(v)].load(), 1u) << tf_insert_verdict_name(v);
  }
  // The tree is unchanged by the refusals.
  core::Pose3 out;
  EXPECT_EQ(b.lookup("map", "base_link", 1.0, out), TfLookupStatus::kOk);
}

TEST(TfBuffer, NearUnitQuaternionsAreNormalised) {
  TfCounters b_counts;
  TfBuffer b(small_params(), b_counts);
  core::Pose3 p = pose(0, 0, 0, 0.3);
  p.rotation.coeffs() *= 1.005;
  ASSERT_EQ(b.insert(tf("map", "odom", 0.0, p), true), TfInsertVerdict::kAccepted);
  core::Pose3 out;
  ASSERT_EQ(b.lookup("map", "odom", 0.0, out), TfLookupStatus::kOk);
  EXPECT_NEAR(out.rotation.norm(), 1.0, 1e-12);
}

// Random chains (seeded): the composed lookup equals the product of the
// edges, whichever way round it is asked.
TEST(TfBuffer, RandomChainsComposeLikeTheirEdges) {
  std::mt19937 rng(27);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  TfCounters b_counts;
  TfBuffer b(small_params(), b_counts);
  const char* names[] = {"a", "b", "c", "d", "e"};
  core::Pose3 expected;  // a <- e
  for (int i = 0; i < 4; ++i) {
    const core::Pose3 e = {Eigen::Vector3d(u(rng), u(rng), u(rng)),
                           Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized()};
    ASSERT_EQ(b.insert(tf(names[i], names[i + 1], 0.0, e), true), TfInsertVerdict::kAccepted);
    expected = {expected.translation_m + expected.rotation * e.translation_m,
                expected.rotation * e.rotation};
  }
  const Eigen::Vector3d probe(u(rng), u(rng), u(rng));
  core::Pose3 a_from_e;
  core::Pose3 e_from_a;
  ASSERT_EQ(b.lookup("a", "e", 0.0, a_from_e), TfLookupStatus::kOk);
  ASSERT_EQ(b.lookup("e", "a", 0.0, e_from_a), TfLookupStatus::kOk);
  EXPECT_LT((apply(a_from_e, probe) - apply(expected, probe)).norm(), 1e-9);
  EXPECT_LT((apply(e_from_a, apply(a_from_e, probe)) - probe).norm(), 1e-9);
}

TEST(TfBuffer, InsertAndLookupAllocateNothing) {
#if !RAMP_COUNTS_ALLOCATIONS
  GTEST_SKIP() << "allocation counter not linked (TSan build)";
#else
  TfCounters b_counts;
  TfBuffer b(small_params(), b_counts);
  const rt::AllocationScope scope;
  for (int i = 0; i < 40; ++i) {
    (void)b.insert(tf("map", "odom", 0.1 * i, pose(i, 0, 0, 0)), false);
    (void)b.insert(tf("odom", "base_link", 0.1 * i, pose(0, i, 0, 0)), false);
  }
  core::Pose3 out;
  (void)b.lookup("map", "base_link", 3.0, out);
  (void)b.lookup("base_link", "nowhere", 0.0, out);
  EXPECT_EQ(scope.count(), 0u);
#endif
}

}  // namespace
}  // namespace ramp::app
