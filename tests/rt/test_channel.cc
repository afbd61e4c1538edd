#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <thread>
#include <type_traits>
#include <vector>

#include "ramp/rt/channel.hpp"

namespace ramp::rt {
namespace {

// ---- The direction is in the type: checked by the compiler ----

template <class E>
concept CanWriteMailbox = requires(E& e) {
  e.back();
  e.publish();
};
template <class E>
concept CanReadMailbox = requires(E& e) {
  e.try_take();
  e.front();
};
static_assert(CanWriteMailbox<MailboxWriter<int>> && !CanReadMailbox<MailboxWriter<int>>);
static_assert(CanReadMailbox<MailboxReader<int>> && !CanWriteMailbox<MailboxReader<int>>);

template <class E>
concept CanPush = requires(E& e) {
  e.try_push(1);
};
template <class E>
concept CanPop = requires(E& e, int& out) {
  e.try_pop(out);
  e.front();
  e.pop();
};
static_assert(CanPush<RingWriter<int>> && !CanPop<RingWriter<int>>);
static_assert(CanPop<RingReader<int>> && !CanPush<RingReader<int>>);

template <class E>
concept CanFill = requires(E& e, int* b) {
  e.acquire();
  e.submit(b);
};
template <class E>
concept CanDrain = requires(E& e, int* b) {
  e.take();
  e.release(b);
};
static_assert(CanFill<PoolWriter<int>> && !CanDrain<PoolWriter<int>>);
static_assert(CanDrain<PoolReader<int>> && !CanFill<PoolReader<int>>);

template <class E>
concept CanStore = requires(E& e) {
  e.store(1);
};
template <class E>
concept CanLoad = requires(E& e) {
  e.load();
};
static_assert(CanStore<ValueWriter<int>> && !CanLoad<ValueWriter<int>>);
static_assert(CanLoad<ValueReader<int>> && !CanStore<ValueReader<int>>);

// Each end exists once: moved, never copied.
template <class E>
constexpr bool kMoveOnly =
    !std::is_copy_constructible_v<E> && !std::is_copy_assignable_v<E> &&
    std::is_nothrow_move_constructible_v<E> && std::is_nothrow_move_assignable_v<E>;
static_assert(kMoveOnly<MailboxWriter<int>> && kMoveOnly<MailboxReader<int>>);
static_assert(kMoveOnly<RingWriter<int>> && kMoveOnly<RingReader<int>>);
static_assert(kMoveOnly<PoolWriter<int>> && kMoveOnly<PoolReader<int>>);
static_assert(kMoveOnly<ValueWriter<int>> && kMoveOnly<ValueReader<int>>);

// ---- Behaviour through the ends ----

TEST(Channel, MailboxEndsShareOneMailbox) {
  auto [tx, rx] = make_mailbox<std::vector<int>>();
  tx.init([](std::vector<int>& v) { v.assign(8, 0); });
  EXPECT_FALSE(rx.try_take()) << "nothing published yet";
  EXPECT_EQ(rx.front().size(), 8u) << "init shaped the reader's buffer too";
  tx.back()[0] = 7;
  tx.publish();
  const MailboxReader<std::vector<int>> moved = std::move(rx);
  ASSERT_TRUE(moved.try_take());
  EXPECT_EQ(moved.front()[0], 7);
  EXPECT_EQ(moved.published(), 1u);
  EXPECT_FALSE(rx.connected())
      << "the moved-from end is unconnected";  // NOLINT(bugprone-use-after-move)
}

TEST(Channel, DefaultEndIsUnconnected) {
  const MailboxWriter<int> w;
  const RingReader<int> r;
  EXPECT_FALSE(w.connected());
  EXPECT_FALSE(r.connected());
  auto [tx, rx] = make_ring<int>(2);
  EXPECT_TRUE(tx.connected());
  EXPECT_TRUE(rx.connected());
}

TEST(Channel, RingEndsKeepOrderAndBound) {
  auto [tx, rx] = make_ring<int>(2);
  EXPECT_EQ(tx.capacity(), 2u);
  EXPECT_TRUE(tx.try_push(1));
  EXPECT_TRUE(tx.try_push(2));
  EXPECT_FALSE(tx.try_push(3)) << "full";
  int v = 0;
  ASSERT_TRUE(rx.try_pop(v));
  EXPECT_EQ(v, 1);
  ASSERT_NE(rx.front(), nullptr);
  EXPECT_EQ(*rx.front(), 2);
  rx.pop();
  EXPECT_EQ(rx.front(), nullptr);
  EXPECT_THROW((void)make_ring<int>(0), std::invalid_argument);
}

TEST(Channel, PoolBuffersTravelAndComeBack) {
  auto [fill, drain] = make_pool<std::vector<int>>(2, [](std::vector<int>& b) { b.resize(4); });
  std::vector<int>* a = fill.acquire();
  std::vector<int>* b = fill.acquire();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(a->size(), 4u) << "shaped at construction";
  EXPECT_EQ(fill.acquire(), nullptr) << "both buffers are out";
  EXPECT_EQ(drain.take(), nullptr) << "none submitted yet";
  fill.submit(b);
  fill.submit(a);
  EXPECT_EQ(drain.take(), b) << "oldest first";
  drain.release(b);
  EXPECT_EQ(fill.acquire(), b) << "a released buffer is free again";
  EXPECT_EQ(drain.take(), a);
}

TEST(Channel, ValueFansOutToSeveralReaders) {
  auto [tx, rx] = make_value<std::int64_t>(-1);
  const ValueReader<std::int64_t> second = rx.another();
  EXPECT_EQ(rx.load(), -1);
  tx.store(42);
  EXPECT_EQ(rx.load(), 42);
  EXPECT_EQ(second.load(), 42);
}

// The pool is a new path between two threads: a producer fills every buffer
// with one sequence number, the consumer checks it and gives it back. No
// buffer may be seen torn, twice or out of order, none may be lost (TSan in CI).
TEST(Channel, PoolStressNoTornLostOrReorderedBuffers) {
  constexpr std::uint64_t kBuffers = 20'000;
  using Buffer = std::array<std::uint64_t, 32>;
  auto [fill, drain] = make_pool<Buffer>(4, [](Buffer& b) { b.fill(0); });
  std::thread producer([&fill = fill] {
    for (std::uint64_t seq = 1; seq <= kBuffers;) {
      Buffer* b = fill.acquire();
      if (b == nullptr) continue;  // the consumer is behind: try again
      b->fill(seq++);
      fill.submit(b);
    }
  });
  std::uint64_t expected = 1;
  while (expected <= kBuffers) {
    Buffer* b = drain.take();
    if (b == nullptr) continue;
    for (auto w : *b) ASSERT_EQ(w, expected) << "torn, lost or reordered buffer";
    ++expected;
    drain.release(b);
  }
  producer.join();
  EXPECT_EQ(drain.take(), nullptr);
}

}  // namespace
}  // namespace ramp::rt
