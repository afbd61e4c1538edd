// Where the shared captures live, and how a test skips when they are absent.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace ramp::test {

inline std::filesystem::path shared_path(const std::string& relative) {
  return std::filesystem::path(RAMP_SHARED_DIR) / relative;
}

}  // namespace ramp::test

// Skips the current test with a clear message when a shared file is missing.
#define RAMP_REQUIRE_SHARED(relative)                                                       \
  do {                                                                                      \
    if (!std::filesystem::exists(::ramp::test::shared_path(relative))) {                    \
      GTEST_SKIP() << "shared data " << ::ramp::test::shared_path(relative)                 \
                   << " is absent (it ships beside the repository in CI, not in a clone)"; \
    }                                                                                       \
  } while (0)
