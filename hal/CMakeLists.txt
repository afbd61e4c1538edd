# hal: wire bytes <-> core types. LiDAR UDP/pcap in, CAN wheel commands out.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
file(GLOB_RECURSE RAMP_HAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
# The Velodyne calibration file is read with yaml-cpp.
find_package(yaml-cpp REQUIRED)
add_library(ramp_hal STATIC ${RAMP_HAL_SOURCES})
target_link_libraries(ramp_hal PRIVATE yaml-cpp)
target_include_directories(ramp_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ramp_hal PUBLIC ramp_core PkgConfig::PCAP PRIVATE nlohmann_json::nlohmann_json
                      ramp_options)
# rt: the counter type (rt::Counter) of the hal counter structs.
target_link_libraries(ramp_hal PUBLIC ramp_rt)
