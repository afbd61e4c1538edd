// Whether this test binary is built with ASan or TSan: whole real-time or
// physics trials skip themselves there (a simulated second costs ~18 s).
#pragma once

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RAMP_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define RAMP_TEST_SANITIZED 1
#endif
#endif

namespace ramp::test {
#ifdef RAMP_TEST_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
}  // namespace ramp::test
