// Counts heap allocations, to prove in tests that a loop allocates nothing
// after warm-up.
//
// Link the target ramp_rt_allocation_counter (it replaces the global
// operator new / delete with counting versions that forward to malloc), then:
//
//   const auto before = ramp::rt::allocations_on_this_thread();
//   loop();
//   EXPECT_EQ(ramp::rt::allocations_on_this_thread() - before, 0u);
//
// Only operator new is counted: malloc from C code is not (core and rt do not
// call it on hot paths). Only for tests and benchmarks, never the product.
#pragma once

#include <cstdint>

namespace ramp::rt {

// Allocations made by the calling thread since it started.
[[nodiscard]] std::uint64_t allocations_on_this_thread() noexcept;
// Allocations made by every thread since the process started.
[[nodiscard]] std::uint64_t allocations_total() noexcept;

// Counts the allocations of the calling thread within its lifetime.
class AllocationScope {
 public:
  AllocationScope() noexcept : start_(allocations_on_this_thread()) {}
  [[nodiscard]] std::uint64_t count() const noexcept {
    return allocations_on_this_thread() - start_;
  }

 private:
  std::uint64_t start_;
};

}  // namespace ramp::rt
