# ramp-sim: the MuJoCo test bench. Its own executable; the onboard binary
# `ramp` never links MuJoCo. Only mujoco_vehicle.cc includes MuJoCo headers
# (the adapter: 3.x changed the API), so the rest builds against any engine.
# Debian libmujoco-dev 2.2.2 (its CMake package needs libqhull-dev too). Without
# it the bench is skipped, and the robot's own build is unaffected.
find_package(mujoco QUIET)
if(NOT mujoco_FOUND)
  message(STATUS "ramp-sim: MuJoCo not found (apt-get install libmujoco-dev libqhull-dev): skipped")
  return()
endif()

# An experiment's manifest.json names the commit ramp-sim was built from
# (source_commit.cmake, run at every build) and the SHA-256 of its inputs
# (OpenSSL's libcrypto, Debian libssl-dev).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
set(RAMP_SIM_COMMIT_FILE ${CMAKE_CURRENT_BINARY_DIR}/source_commit.cc)
add_custom_target(ramp_sim_source_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${RAMP_SIM_COMMIT_FILE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/source_commit.cmake
  BYPRODUCTS ${RAMP_SIM_COMMIT_FILE}
  COMMENT "ramp-sim: the source commit")

file(GLOB RAMP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM RAMP_SIM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(ramp_sim STATIC ${RAMP_SIM_SOURCES} ${RAMP_SIM_COMMIT_FILE})
add_dependencies(ramp_sim ramp_sim_source_commit)
target_link_libraries(ramp_sim PUBLIC ramp_app nlohmann_json::nlohmann_json
                      PRIVATE mujoco::mujoco OpenSSL::Crypto ramp_options)
target_compile_definitions(ramp_sim PUBLIC
  RAMP_SIM_FIGURES_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/figures.py"
  RAMP_SIM_RAMP_BINARY="$<TARGET_FILE:ramp>")  # what `ramp-sim hil` runs by default

add_executable(ramp-sim main.cc)
target_link_libraries(ramp-sim PRIVATE ramp_sim ramp_options)
set_target_properties(ramp-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(ramp-sim ramp)  # ramp-sim hil runs the onboard binary
# The ramp-sim package (cmake/packaging.cmake): the binary and the figures
# script it runs (install_paths.cc finds both beside it).
install(TARGETS ramp-sim RUNTIME DESTINATION bin COMPONENT sim)
install(FILES figures.py animate.py trial_mcap.py mcap_read.py DESTINATION share/ramp-sim COMPONENT sim)
