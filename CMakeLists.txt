cmake_minimum_required(VERSION 3.25)
if(NOT CMAKE_TOOLCHAIN_FILE)
  set(CMAKE_TOOLCHAIN_FILE "${CMAKE_CURRENT_LIST_DIR}/toolchain/native.cmake" CACHE FILEPATH "")
endif()
project(ramp VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# -O2 -g is CMake's RelWithDebInfo; the planner wants -O3.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")

include(toolchain/project_options.cmake)

# What to build (the arm64 cross build leaves the bench ramp-sim out: app/CMakeLists.txt).
option(RAMP_BUILD_HAL "Build hal/" ON)
option(RAMP_BUILD_APP "Build app/ (the ramp binary)" ON)
option(RAMP_BUILD_TESTS "Build tests" ON)
option(RAMP_BUILD_BENCH "Build benchmarks" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
# JSON (the Ouster metadata) through nlohmann-json, header-only.
find_package(nlohmann_json 3.10 REQUIRED)

# Data flow, bottom up: rt (generic runtime), core (pure algorithms),
# hal (wire bytes <-> core types), app (wiring). Each library sees only the
# include directories of what it links, so a dependency in the wrong
# direction does not compile.
add_subdirectory(rt)
add_subdirectory(core)
if(RAMP_BUILD_HAL)
  add_subdirectory(hal)
endif()
if(RAMP_BUILD_APP)
  add_subdirectory(app)
  # Install rules and the Debian packages (scripts/package).
  add_subdirectory(config)
  include(cmake/packaging.cmake)
endif()
if(RAMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
