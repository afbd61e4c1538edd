// Bounded single-producer single-consumer ring for streams (slices, commands).
//
// Wait-free on both sides, allocation-free after construction. One thread may
// call try_push, one other thread try_pop / front; capacity is fixed at
// construction. Head and tail sit on their own cache lines and each side
// caches the other's index, so the common case touches no shared line.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace ramp::rt {

inline constexpr std::size_t kCacheLineBytes = 64;

template <class T>
class SpscRing {
  static_assert(std::is_nothrow_move_constructible_v<T> || std::is_nothrow_copy_constructible_v<T>,
                "ring elements must move without throwing");

 public:
  // Configuration time only: allocates capacity + 1 slots (one stays empty to
  // tell full from empty). Throws std::invalid_argument on capacity 0.
  explicit SpscRing(std::size_t capacity)
      : slots_(checked(capacity) + 1), storage_(allocate(slots_)) {}
  ~SpscRing() {
    while (front() != nullptr) pop();
    ::operator delete(storage_, std::align_val_t{alignof(Slot)});
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // Producer only. False (and the value untouched) when full.
  template <class... Args>
  [[nodiscard]] bool try_emplace(Args&&... args) noexcept(
      std::is_nothrow_constructible_v<T, Args...>) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = head + 1 == slots_ ? 0 : head + 1;
    if (next == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (next == tail_cache_) return false;
    }
    new (&storage_[head]) T(std::forward<Args>(args)...);
    head_.store(next, std::memory_order_release);
    return true;
  }
  [[nodiscard]] bool try_push(const T& v) noexcept(std::is_nothrow_copy_constructible_v<T>) {
    return try_emplace(v);
  }
  [[nodiscard]] bool try_push(T&& v) noexcept(std::is_nothrow_move_constructible_v<T>) {
    return try_emplace(std::move(v));
  }

  // Consumer only. The oldest element, or nullptr when empty.
  [[nodiscard]] T* front() noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return nullptr;
    }
    return std::launder(reinterpret_cast<T*>(&storage_[tail]));
  }
  // Consumer only: drops the oldest element (no-op when empty).
  void pop() noexcept {
    T* f = front();  // also refreshes head_cache_, which front() relies on
    if (f == nullptr) return;
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    f->~T();
    tail_.store(tail + 1 == slots_ ? 0 : tail + 1, std::memory_order_release);
  }
  // Consumer only: moves the oldest element into `out`. False when empty.
  [[nodiscard]] bool try_pop(T& out) noexcept(std::is_nothrow_move_assignable_v<T>) {
    T* f = front();
    if (f == nullptr) return false;
    out = std::move(*f);
    f->~T();
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    tail_.store(tail + 1 == slots_ ? 0 : tail + 1, std::memory_order_release);
    return true;
  }

  // Either side; a snapshot that may be stale by the time it is read.
  [[nodiscard]] std::size_t size_approx() const noexcept {
    const std::size_t head = head_.load(std::memory_order_acquire);
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    return head >= tail ? head - tail : slots_ - tail + head;
  }
  [[nodiscard]] std::size_t capacity() const noexcept { return slots_ - 1; }

 private:
  struct alignas(T) Slot {
    unsigned char bytes[sizeof(T)];
  };
  static std::size_t checked(std::size_t capacity) {
    if (capacity == 0) throw std::invalid_argument("SpscRing capacity must be > 0");
    return capacity;
  }
  static Slot* allocate(std::size_t n) {
    return static_cast<Slot*>(::operator new(n * sizeof(Slot), std::align_val_t{alignof(Slot)}));
  }

  const std::size_t slots_;
  Slot* const storage_;
  alignas(kCacheLineBytes) std::atomic<std::size_t> head_{0};  // written by the producer
  std::size_t tail_cache_ = 0;                                 // producer's view of tail_
  alignas(kCacheLineBytes) std::atomic<std::size_t> tail_{0};  // written by the consumer
  std::size_t head_cache_ = 0;                                 // consumer's view of head_
  char pad_[kCacheLineBytes - sizeof(std::size_t)] = {};
};

}  // namespace ramp::rt
