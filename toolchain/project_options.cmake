# Compiler flags shared by every target: warnings, sanitizers, fuzzing.
option(RAMP_WERROR "Treat warnings as errors (CI)" OFF)
set(RAMP_SANITIZE "" CACHE STRING "Sanitizers: '', 'address,undefined' or 'thread'")
option(RAMP_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(RAMP_NATIVE_ARCH "Tune for the build machine (-march=native)" ON)

add_library(ramp_options INTERFACE)
target_compile_features(ramp_options INTERFACE cxx_std_20)
target_compile_options(ramp_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wno-missing-field-initializers $<$<BOOL:${RAMP_WERROR}>:-Werror>)
# The planner asks clang to vectorise its rollout loops; at -O1 (sanitizer
# builds) clang declines and says so. That is expected there, not an error.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(ramp_options INTERFACE -Wno-pass-failed)
endif()
if(RAMP_NATIVE_ARCH AND NOT CMAKE_CROSSCOMPILING)
  target_compile_options(ramp_options INTERFACE -march=native)
endif()
if(RAMP_SANITIZE)
  target_compile_options(ramp_options INTERFACE -fsanitize=${RAMP_SANITIZE} -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  target_link_options(ramp_options INTERFACE -fsanitize=${RAMP_SANITIZE})
  # ASan intercepts mlockall badly and the real-time set-up is best-effort anyway.
endif()
if(RAMP_FUZZ)
  # Coverage instrumentation in every library, not only in the fuzz target's
  # own file: without it libFuzzer is blind to the parsers it fuzzes.
  target_compile_options(ramp_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
