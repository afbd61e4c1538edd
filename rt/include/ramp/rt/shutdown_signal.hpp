// SIGINT / SIGTERM -> a flag the threads poll, for a clean shutdown.
#pragma once

#include <atomic>

namespace ramp::rt {

// Installs handlers for SIGINT and SIGTERM (configuration time). The first
// signal sets the flag; a second one restores the default action, so a stuck
// process can still be killed with another Ctrl-C.
void install_shutdown_handlers();

// True once SIGINT or SIGTERM arrived (or request_shutdown was called).
[[nodiscard]] bool shutdown_requested() noexcept;
void request_shutdown() noexcept;

}  // namespace ramp::rt
