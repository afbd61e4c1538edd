#include "ramp/rt/shutdown_signal.hpp"

#include <signal.h>

#include <cstring>

namespace ramp::rt {
namespace {

// A signal handler may only touch lock-free atomics: this is the one
// process-wide flag, by nature of signals.
std::atomic<bool> g_shutdown{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_signal(int sig) {
  if (g_shutdown.exchange(true)) {
    signal(sig, SIG_DFL);
    raise(sig);
  }
}

}  // namespace

void install_shutdown_handlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof(sa));
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool shutdown_requested() noexcept { return g_shutdown.load(std::memory_order_acquire); }
void request_shutdown() noexcept { g_shutdown.store(true, std::memory_order_release); }

}  // namespace ramp::rt
