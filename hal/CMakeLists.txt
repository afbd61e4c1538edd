# hal: wire bytes <-> core types. LiDAR UDP/pcap in, CAN wheel commands out.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
file(GLOB_RECURSE RAMP_HAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
# The Velodyne calibration file is read with yaml-cpp. The aarch64 cross build
# of core/rt/hal has none (Debian's libyaml-cpp-dev is not co-installable
# across architectures): there hal refuses calibration files and decodes with
# the built-in tables (velodyne_calibration_no_yaml.cc).
find_package(yaml-cpp QUIET)
set(RAMP_HAL_CALIBRATION_YAML ${CMAKE_CURRENT_SOURCE_DIR}/src/lidar/velodyne_calibration_yaml.cc)
set(RAMP_HAL_CALIBRATION_NO_YAML
    ${CMAKE_CURRENT_SOURCE_DIR}/src/lidar/velodyne_calibration_no_yaml.cc)
if(yaml-cpp_FOUND)
  list(REMOVE_ITEM RAMP_HAL_SOURCES ${RAMP_HAL_CALIBRATION_NO_YAML})
else()
  message(STATUS "hal: yaml-cpp not found: Velodyne calibration files are not read")
  list(REMOVE_ITEM RAMP_HAL_SOURCES ${RAMP_HAL_CALIBRATION_YAML})
endif()
add_library(ramp_hal STATIC ${RAMP_HAL_SOURCES})
if(yaml-cpp_FOUND)
  target_link_libraries(ramp_hal PRIVATE yaml-cpp)
endif()
target_include_directories(ramp_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ramp_hal PUBLIC ramp_core PkgConfig::PCAP PRIVATE nlohmann_json::nlohmann_json
                      ramp_options)
# rt: the counter type (rt::Counter) of the hal counter structs.
target_link_libraries(ramp_hal PUBLIC ramp_rt)
