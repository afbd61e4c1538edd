# app: wiring. Configuration, the command-line tools and the runtime threads.
find_package(yaml-cpp REQUIRED)
# PNG pictures through libpng.
find_package(PNG REQUIRED)
file(GLOB_RECURSE RAMP_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM RAMP_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
# app/sim/ is the test bench (ramp-sim, MuJoCo): its own executable, never
# linked into the onboard binary.
list(FILTER RAMP_APP_SOURCES EXCLUDE REGEX "^${CMAKE_CURRENT_SOURCE_DIR}/sim/")
add_library(ramp_app STATIC ${RAMP_APP_SOURCES})
target_include_directories(ramp_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ramp_app PUBLIC ramp_core ramp_hal ramp_rt yaml-cpp PNG::PNG Threads::Threads
                      PRIVATE ramp_options)
target_compile_definitions(ramp_app PUBLIC RAMP_VERSION="${PROJECT_VERSION}")

add_executable(ramp main.cc)
target_link_libraries(ramp PRIVATE ramp_app ramp_options)

# The robot build needs no MuJoCo: -DRAMP_BUILD_SIM=OFF leaves the bench out.
option(RAMP_BUILD_SIM "Build the test bench ramp-sim (needs libmujoco-dev)" ON)
if(RAMP_BUILD_SIM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
