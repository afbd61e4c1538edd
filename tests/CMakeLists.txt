# Test, benchmark and fuzzer registration. Labels:
#   unit   plain unit tests (every build)
#   tsan   tests that share data across threads: also run in the TSan build
#   cross  core/rt/hal tests and the ramp binary's checks (version, shipped configs,
#          a replay): also run under qemu-aarch64 in the arm64 cross build
#   fuzz   bounded libFuzzer runs (RAMP_FUZZ builds)
#   e2e    whole-binary runs
#   kernel real Linux CAN stack under qemu-system-x86_64
#   package the Debian packages installed into a clean Debian 12 root (native only)
find_package(GTest REQUIRED)
if(RAMP_BUILD_BENCH AND NOT CMAKE_CROSSCOMPILING)
  find_package(benchmark QUIET)
endif()

# Tests reach the shared captures as ../shared from the repository root; they
# skip with a message when it is absent (a user's clone).
get_filename_component(RAMP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(RAMP_TEST_SUPPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/support)

# ramp_add_test(NAME n SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s])
function(ramp_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main ramp_options)
  target_include_directories(${T_NAME} PRIVATE ${RAMP_TEST_SUPPORT_DIR})
  target_compile_definitions(${T_NAME} PRIVATE RAMP_SHARED_DIR="${RAMP_SHARED_DIR}"
                                               RAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES LABELS "unit;${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml")
endfunction()

# ramp_add_bench(NAME n SOURCES ... [LIBS ...]): Google Benchmark, into build/bin.
function(ramp_add_bench)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT benchmark_FOUND)
    return()
  endif()
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS} benchmark::benchmark ramp_options)
  target_include_directories(${B_NAME} PRIVATE ${RAMP_TEST_SUPPORT_DIR})
  target_compile_definitions(${B_NAME} PRIVATE RAMP_SHARED_DIR="${RAMP_SHARED_DIR}"
                                               RAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# ramp_add_fuzzer(NAME n SOURCES ... [LIBS ...] [SEEDS path...] [RUNS n] [MAX_LEN bytes])
# Builds a libFuzzer target (RAMP_FUZZ=ON, clang) and a ctest that is the same
# for the same commit: it replays the checked-in, minimised corpus
# (fuzz/corpus/<n>/ next to the CMakeLists.txt), every input that ever
# crashed (fuzz/regressions/<n>/) and the SEEDS that exist (the shared real
# captures, read in place), then runs RUNS mutations from a fixed seed.
# Random-seed campaigns that look for new bugs are scripts/fuzz, which reads
# the list of targets this function writes to build/fuzz/targets.tsv.
function(ramp_add_fuzzer)
  cmake_parse_arguments(F "" "NAME;RUNS;MAX_LEN" "SOURCES;LIBS;SEEDS" ${ARGN})
  if(NOT RAMP_FUZZ)
    return()
  endif()
  if(NOT F_RUNS)
    set(F_RUNS 20000)
  endif()
  if(NOT F_MAX_LEN)
    set(F_MAX_LEN 4096)
  endif()
  add_executable(${F_NAME} ${F_SOURCES})
  target_compile_options(${F_NAME} PRIVATE -fsanitize=fuzzer)
  target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${F_NAME} PRIVATE ${F_LIBS} ramp_options)
  target_include_directories(${F_NAME} PRIVATE ${RAMP_TEST_SUPPORT_DIR})
  set_target_properties(${F_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${F_NAME})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${F_NAME})
  string(JOIN "," seeds ${F_SEEDS})
  file(APPEND ${CMAKE_BINARY_DIR}/fuzz/targets.tsv
       "${F_NAME}\t${CMAKE_BINARY_DIR}/fuzz/${F_NAME}\t${corpus}\t${regressions}\t${F_MAX_LEN}\t${seeds}\n")
  add_test(NAME ${F_NAME}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
            ${PROJECT_SOURCE_DIR}/tests/support/run_fuzzer.sh $<TARGET_FILE:${F_NAME}>
            ${CMAKE_BINARY_DIR}/fuzz/${F_NAME}.work ${F_RUNS} ${F_MAX_LEN} ${corpus} ${regressions}
            ${F_SEEDS})
  set_tests_properties(${F_NAME} PROPERTIES LABELS "fuzz" TIMEOUT 900)
endfunction()
if(RAMP_FUZZ)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz/targets.tsv "")
endif()

# Source checks: every function over 100 lines in core/ hal/ rt/ app/ is in
# tests/source/long_functions.allow with its reason (universal-ctags; skips without it).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME test_long_functions
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/source/check_long_functions.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_long_functions PROPERTIES LABELS "unit" SKIP_RETURN_CODE 77 TIMEOUT 60)
endif()

foreach(dir rt core hal app e2e sim package)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    if((dir STREQUAL "hal" AND NOT RAMP_BUILD_HAL) OR
       ((dir STREQUAL "app" OR dir STREQUAL "e2e" OR dir STREQUAL "sim" OR dir STREQUAL "package")
        AND NOT RAMP_BUILD_APP) OR (dir STREQUAL "package" AND CMAKE_CROSSCOMPILING))
      continue()
    endif()
    add_subdirectory(${dir})
  endif()
endforeach()
