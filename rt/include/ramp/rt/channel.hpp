// One-direction ends of the lock-free channels (PX4's uORB Publication /
// Subscription members as the model): a task holds a writer end for what it
// produces and a reader end for what it consumes, so its place in the data
// flow reads from its constructor, and the compiler refuses a reader that
// writes (a reader end has no write-side member, a writer end no read-side
// one). Ends are move-only: each one exists exactly once, so "one writer, one
// reader" is a property of the program text, not a comment.
//
// Every factory runs at configuration time (it allocates the channel's
// storage, shared by its two ends); everything on the ends afterwards is
// wait-free, allocation-free and noexcept, as the channels themselves.
//
//   auto [map_tx, map_rx] = rt::make_mailbox<Map>();            // latest value
//   auto [cmd_tx, cmd_rx] = rt::make_ring<Command>(16);         // stream
//   auto [fill, drain]    = rt::make_pool<Buffer>(8, shape);    // buffers that travel
//   auto [stamp_tx, stamp_rx] = rt::make_value<std::int64_t>(0); // one lock-free value
//
// A default-constructed end is unconnected (an optional output nobody reads):
// check connected() before using it.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "ramp/rt/mailbox.hpp"
#include "ramp/rt/spsc_ring.hpp"

namespace ramp::rt {

// The shared storage behind one end: move-only, unconnected when empty.
template <class State>
class ChannelEnd {
 public:
  ChannelEnd() noexcept = default;
  explicit ChannelEnd(std::shared_ptr<State> s) noexcept : state_(std::move(s)) {}
  ChannelEnd(const ChannelEnd&) = delete;
  ChannelEnd& operator=(const ChannelEnd&) = delete;
  ChannelEnd(ChannelEnd&&) noexcept = default;
  ChannelEnd& operator=(ChannelEnd&&) noexcept = default;
  ~ChannelEnd() = default;

  [[nodiscard]] bool connected() const noexcept { return state_ != nullptr; }

 protected:
  [[nodiscard]] State& state() const noexcept { return *state_; }
  // Configuration time: for an end type that hands out further reader ends.
  [[nodiscard]] const std::shared_ptr<State>& shared() const noexcept { return state_; }

 private:
  std::shared_ptr<State> state_;
};

// Both ends of one channel, as the factories return them.
template <class Writer, class Reader>
struct Ends {
  Writer writer;
  Reader reader;
};

// ---- Latest-value mailbox (mailbox.hpp) ----

template <class T>
class MailboxWriter : public ChannelEnd<Mailbox<T>> {
 public:
  using ChannelEnd<Mailbox<T>>::ChannelEnd;
  // Configuration time, before either thread runs: shape all three buffers
  // (e.g. preallocate a map's arrays); f(T&) once per buffer.
  template <class F>
  void init(F&& f) {
    this->state().init(std::forward<F>(f));
  }
  // Writer thread: the buffer to fill, then publish() it.
  [[nodiscard]] T& back() const noexcept { return this->state().back(); }
  void publish() const noexcept { this->state().publish(); }
};

template <class T>
class MailboxReader : public ChannelEnd<Mailbox<T>> {
 public:
  using ChannelEnd<Mailbox<T>>::ChannelEnd;
  // Reader thread: true when a newer value was taken; it is then at front().
  [[nodiscard]] bool try_take() const noexcept { return this->state().try_take(); }
  [[nodiscard]] const T& front() const noexcept { return this->state().front(); }
  // How many values the writer published (to count the ones never taken).
  [[nodiscard]] std::uint64_t published() const noexcept { return this->state().published(); }
};

template <class T>
using MailboxEnds = Ends<MailboxWriter<T>, MailboxReader<T>>;

template <class T>
[[nodiscard]] MailboxEnds<T> make_mailbox() {
  auto box = std::make_shared<Mailbox<T>>();
  return {MailboxWriter<T>(box), MailboxReader<T>(box)};
}

// ---- Bounded SPSC ring (spsc_ring.hpp) ----

template <class T>
class RingWriter : public ChannelEnd<SpscRing<T>> {
 public:
  using ChannelEnd<SpscRing<T>>::ChannelEnd;
  // Producer thread. False (value untouched) when full.
  [[nodiscard]] bool try_push(const T& v) const noexcept(std::is_nothrow_copy_constructible_v<T>) {
    return this->state().try_push(v);
  }
  [[nodiscard]] bool try_push(T&& v) const noexcept(std::is_nothrow_move_constructible_v<T>) {
    return this->state().try_push(std::move(v));
  }
  [[nodiscard]] std::size_t capacity() const noexcept { return this->state().capacity(); }
};

template <class T>
class RingReader : public ChannelEnd<SpscRing<T>> {
 public:
  using ChannelEnd<SpscRing<T>>::ChannelEnd;
  // Consumer thread: the oldest element (nullptr when empty), pop() drops it.
  [[nodiscard]] T* front() const noexcept { return this->state().front(); }
  void pop() const noexcept { this->state().pop(); }
  [[nodiscard]] bool try_pop(T& out) const noexcept(std::is_nothrow_move_assignable_v<T>) {
    return this->state().try_pop(out);
  }
  [[nodiscard]] std::size_t size_approx() const noexcept { return this->state().size_approx(); }
};

template <class T>
using RingEnds = Ends<RingWriter<T>, RingReader<T>>;

// Throws std::invalid_argument on capacity 0.
template <class T>
[[nodiscard]] RingEnds<T> make_ring(std::size_t capacity) {
  auto ring = std::make_shared<SpscRing<T>>(capacity);
  return {RingWriter<T>(ring), RingReader<T>(ring)};
}

// ---- Buffer pool: fixed buffers travelling between two threads ----
//
// The producer acquires a free buffer, fills it and submits it; the consumer
// takes the oldest filled one and releases it when done. Two SPSC rings of
// pointers (free: consumer -> producer, full: producer -> consumer), so large
// buffers move between threads without a copy and without allocating.
template <class T>
class BufferPool {
 public:
  template <class Shape>
  BufferPool(std::size_t buffers, Shape&& shape)
      : storage_(buffers), free_(buffers), full_(buffers) {
    for (auto& b : storage_) {
      shape(b);
      (void)free_.try_push(&b);
    }
  }
  BufferPool(const BufferPool&) = delete;
  BufferPool& operator=(const BufferPool&) = delete;

  [[nodiscard]] T* acquire() noexcept { return pop(free_); }
  // Never fails: at most `buffers` exist and each ring holds them all.
  void submit(T* b) noexcept { (void)full_.try_push(b); }
  [[nodiscard]] T* take() noexcept { return pop(full_); }
  void release(T* b) noexcept { (void)free_.try_push(b); }
  [[nodiscard]] std::size_t buffers() const noexcept { return storage_.size(); }

 private:
  static T* pop(SpscRing<T*>& r) noexcept {
    T* b = nullptr;
    return r.try_pop(b) ? b : nullptr;
  }
  std::vector<T> storage_;
  SpscRing<T*> free_;
  SpscRing<T*> full_;
};

template <class T>
class PoolWriter : public ChannelEnd<BufferPool<T>> {
 public:
  using ChannelEnd<BufferPool<T>>::ChannelEnd;
  // Producer thread: a free buffer to fill, or nullptr when the consumer is behind.
  [[nodiscard]] T* acquire() const noexcept { return this->state().acquire(); }
  // Producer thread: hands a filled buffer (from acquire()) to the consumer.
  void submit(T* b) const noexcept { this->state().submit(b); }
};

template <class T>
class PoolReader : public ChannelEnd<BufferPool<T>> {
 public:
  using ChannelEnd<BufferPool<T>>::ChannelEnd;
  // Consumer thread: the oldest filled buffer, or nullptr.
  [[nodiscard]] T* take() const noexcept { return this->state().take(); }
  // Consumer thread: gives a buffer from take() back to the producer.
  void release(T* b) const noexcept { this->state().release(b); }
};

template <class T>
using PoolEnds = Ends<PoolWriter<T>, PoolReader<T>>;

// `buffers` default-constructed Ts, each given to shape(T&) once (size them here).
template <class T, class Shape>
[[nodiscard]] PoolEnds<T> make_pool(std::size_t buffers, Shape&& shape) {
  auto pool = std::make_shared<BufferPool<T>>(buffers, std::forward<Shape>(shape));
  return {PoolWriter<T>(pool), PoolReader<T>(pool)};
}

// ---- One lock-free value (a time stamp, a flag) ----
//
// The writer stores, readers load the latest. The one case with several
// readers: another() makes one more reader end, at configuration time; the
// writer end stays unique.
template <class T>
class ValueWriter : public ChannelEnd<std::atomic<T>> {
 public:
  using ChannelEnd<std::atomic<T>>::ChannelEnd;
  void store(T v, std::memory_order o = std::memory_order_release) const noexcept {
    this->state().store(v, o);
  }
};

template <class T>
class ValueReader : public ChannelEnd<std::atomic<T>> {
 public:
  using ChannelEnd<std::atomic<T>>::ChannelEnd;
  [[nodiscard]] T load(std::memory_order o = std::memory_order_acquire) const noexcept {
    return this->state().load(o);
  }
  // Configuration time: a second reader of the same value.
  [[nodiscard]] ValueReader another() const { return ValueReader(this->shared()); }
};

template <class T>
using ValueEnds = Ends<ValueWriter<T>, ValueReader<T>>;

template <class T>
[[nodiscard]] ValueEnds<T> make_value(T initial) {
  static_assert(std::atomic<T>::is_always_lock_free, "a value channel must be lock-free");
  auto v = std::make_shared<std::atomic<T>>(initial);
  return {ValueWriter<T>(v), ValueReader<T>(v)};
}

}  // namespace ramp::rt
