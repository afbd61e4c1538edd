// One counter type for the whole stack (PX4 perf counters as the model).
//
// A Counter has exactly one writer thread (the task that owns it) and any
// number of readers (status line, final report, telemetry). The writer does a
// relaxed load + store, not a read-modify-write: with one writer nothing can be
// lost, and it costs a plain increment. Readers see a recent value, never a
// torn one. Lock-free, allocation-free, noexcept: real-time safe on both sides.
//
// Copying a Counter takes a snapshot (so "copy the struct" still reads a
// counter struct); it is not a second writer.
//
// Each counter struct describes its fields once, for every walker
// (counter_schema.hpp):
//   struct MyCounters {
//     rt::Counter frames;
//     template <class V> void visit(V& v) const {
//       v.counter("frames", frames, "frames", "frames received");
//     }
//   };
#pragma once

#include <atomic>
#include <cstdint>

namespace ramp::rt {

class Counter {
 public:
  Counter() noexcept = default;
  Counter(const Counter& o) noexcept : value_(o.load()) {}
  Counter& operator=(const Counter& o) noexcept {
    set(o.load());
    return *this;
  }

  // Writer side (the owning thread only).
  void add(std::uint64_t n) noexcept {
    value_.store(value_.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }
  void inc() noexcept { add(1); }
  // For gauges ("last update took", "cells free"): the latest value.
  void set(std::uint64_t v) noexcept { value_.store(v, std::memory_order_relaxed); }
  Counter& operator++() noexcept {
    inc();
    return *this;
  }
  void operator++(int) noexcept { inc(); }
  Counter& operator+=(std::uint64_t n) noexcept {
    add(n);
    return *this;
  }

  // Reader side (any thread).
  [[nodiscard]] std::uint64_t load() const noexcept {
    return value_.load(std::memory_order_relaxed);
  }
  operator std::uint64_t() const noexcept { return load(); }  // NOLINT: reads like the old field

 private:
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
  std::atomic<std::uint64_t> value_{0};
};

}  // namespace ramp::rt
