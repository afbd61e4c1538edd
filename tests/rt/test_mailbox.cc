#include "ramp/rt/mailbox.hpp"

#include <gtest/gtest.h>

#include <array>
#include <thread>
#include <vector>

namespace ramp::rt {
namespace {

TEST(Mailbox, LatestValueWins) {
  Mailbox<int> box;
  EXPECT_FALSE(box.try_take()) << "nothing published yet";
  box.back() = 1;
  box.publish();
  box.back() = 2;
  box.publish();
  ASSERT_TRUE(box.try_take());
  EXPECT_EQ(box.front(), 2) << "the reader sees the newest value";
  EXPECT_FALSE(box.try_take()) << "no new value since";
  EXPECT_EQ(box.front(), 2) << "the taken value stays readable";
  EXPECT_EQ(box.published(), 2u);
}

TEST(Mailbox, InitShapesEveryBuffer) {
  Mailbox<std::vector<float>> box;
  box.init([](std::vector<float>& v) { v.assign(1000, 0.0f); });
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(box.back().size(), 1000u);
    box.back()[0] = static_cast<float>(i);
    box.publish();
    ASSERT_TRUE(box.try_take());
    EXPECT_EQ(box.front().size(), 1000u);
    EXPECT_EQ(box.front()[0], static_cast<float>(i));
  }
}

// A large snapshot whose fields must never be seen torn: each value is filled
// with one sequence number. Writer and reader run flat out (TSan in CI).
struct Snapshot {
  std::array<std::uint64_t, 64> words{};
};

TEST(Mailbox, StressNoTornOrOlderSnapshots) {
  constexpr std::uint64_t kWrites = 200'000;
  Mailbox<Snapshot> box;
  std::thread writer([&] {
    for (std::uint64_t seq = 1; seq <= kWrites; ++seq) {
      box.back().words.fill(seq);
      box.publish();
    }
  });
  std::uint64_t last = 0;
  std::uint64_t taken = 0;
  while (last < kWrites) {
    if (!box.try_take()) continue;
    const Snapshot& s = box.front();
    const std::uint64_t seq = s.words[0];
    for (auto w : s.words) ASSERT_EQ(w, seq) << "torn snapshot";
    ASSERT_GT(seq, last) << "a snapshot older than one already taken";
    last = seq;
    ++taken;
  }
  writer.join();
  EXPECT_GT(taken, 0u);
}

}  // namespace
}  // namespace ramp::rt
