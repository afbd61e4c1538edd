#include "ramp/rt/allocation_counter.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <thread>
#include <vector>

namespace ramp::rt {
namespace {

// Keeps the compiler from eliding a new/delete pair (clang does at -O2).
template <class T>
void escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
}

TEST(AllocationCounter, CountsThisThreadOnly) {
  AllocationScope scope;
  auto p = std::make_unique<int>(3);
  escape(p.get());
  std::vector<int> v(100);
  escape(v.data());
  EXPECT_EQ(scope.count(), 2u);

  std::uint64_t in_other = 0;
  std::thread other([&] {
    AllocationScope other_scope;
    auto q = std::make_unique<double>(1.0);
    escape(q.get());
    in_other = other_scope.count();
  });
  const auto mine_before_join = scope.count();
  other.join();
  EXPECT_EQ(in_other, 1u);
  EXPECT_EQ(scope.count(), mine_before_join) << "another thread's allocation is not ours";
  EXPECT_GE(allocations_total(), 3u);
}

TEST(AllocationCounter, SeesNothingInAnAllocationFreeLoop) {
  std::vector<int> buffer(1024);
  AllocationScope scope;
  for (int i = 0; i < 1000; ++i) buffer[static_cast<std::size_t>(i)] = i;
  EXPECT_EQ(scope.count(), 0u);
}

TEST(AllocationCounter, AlignedAllocationsAreCountedAndAligned) {
  struct alignas(128) Wide {
    char c[128];
  };
  AllocationScope scope;
  auto w = std::make_unique<Wide>();
  escape(w.get());
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(w.get()) % 128, 0u);
  EXPECT_EQ(scope.count(), 1u);
}

}  // namespace
}  // namespace ramp::rt
