# Native build on the robot computer or a dev machine (x86-64 or aarch64).
# clang is the project compiler: on this code GCC 12 does not vectorise the
# map gathers in the MPPI rollouts (FIELD-NOTES: 25-48 M vs 620+ M sample-steps/s),
# and the fuzzers need clang's libFuzzer.
find_program(RAMP_CLANGXX NAMES clang++-14 clang++)
find_program(RAMP_CLANG NAMES clang-14 clang)
if(RAMP_CLANGXX AND RAMP_CLANG)
  set(CMAKE_CXX_COMPILER "${RAMP_CLANGXX}" CACHE FILEPATH "C++ compiler")
  set(CMAKE_C_COMPILER "${RAMP_CLANG}" CACHE FILEPATH "C compiler")
endif()
