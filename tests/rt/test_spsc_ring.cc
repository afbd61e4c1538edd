#include "ramp/rt/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <thread>

namespace ramp::rt {
namespace {

TEST(SpscRing, FifoOrderAndCapacity) {
  SpscRing<int> ring(3);
  EXPECT_EQ(ring.capacity(), 3u);
  EXPECT_TRUE(ring.try_push(1));
  EXPECT_TRUE(ring.try_push(2));
  EXPECT_TRUE(ring.try_push(3));
  EXPECT_FALSE(ring.try_push(4)) << "full ring must refuse";
  EXPECT_EQ(ring.size_approx(), 3u);
  int v = 0;
  ASSERT_TRUE(ring.try_pop(v));
  EXPECT_EQ(v, 1);
  EXPECT_TRUE(ring.try_push(4));
  for (int expect : {2, 3, 4}) {
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, expect);
  }
  EXPECT_FALSE(ring.try_pop(v));
  EXPECT_EQ(ring.front(), nullptr);
}

TEST(SpscRing, RejectsZeroCapacity) { EXPECT_THROW(SpscRing<int>(0), std::invalid_argument); }

// Every element constructed is destroyed exactly once, including those left
// in the ring at destruction (rigtorp's test idea).
struct Tracked {
  static inline int live = 0;
  explicit Tracked(int) noexcept { ++live; }
  Tracked(const Tracked&) noexcept { ++live; }
  Tracked(Tracked&&) noexcept { ++live; }
  Tracked& operator=(Tracked&&) noexcept = default;
  ~Tracked() { --live; }
};

TEST(SpscRing, DestroysEveryElement) {
  {
    SpscRing<Tracked> ring(4);
    ASSERT_TRUE(ring.try_emplace(1));
    ASSERT_TRUE(ring.try_emplace(2));
    ASSERT_TRUE(ring.try_emplace(3));
    ring.pop();
    EXPECT_EQ(Tracked::live, 2);
  }
  EXPECT_EQ(Tracked::live, 0);
}

TEST(SpscRing, MoveOnlyElements) {
  SpscRing<std::unique_ptr<int>> ring(2);
  ASSERT_TRUE(ring.try_push(std::make_unique<int>(7)));
  std::unique_ptr<int> out;
  ASSERT_TRUE(ring.try_pop(out));
  EXPECT_EQ(*out, 7);
}

// Two threads, a small ring so it is often full and often empty: every value
// arrives once, in order. Run under TSan in the test suite.
TEST(SpscRing, StressTwoThreadsInOrder) {
  constexpr std::uint64_t kCount = 400'000;
  SpscRing<std::uint64_t> ring(15);
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount;) {
      if (ring.try_push(i)) ++i;
    }
  });
  std::uint64_t expect = 0;
  std::uint64_t v = 0;
  while (expect < kCount) {
    if (ring.try_pop(v)) {
      ASSERT_EQ(v, expect);
      ++expect;
    }
  }
  producer.join();
  EXPECT_FALSE(ring.try_pop(v));
}

}  // namespace
}  // namespace ramp::rt
