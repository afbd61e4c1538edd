# core: pure algorithms (mapping, planning). Eigen and TBB only: no I/O, no
# clocks, no threads of its own beyond TBB's arena. Never include hal/, rt/ or DDS.
file(GLOB_RECURSE RAMP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(ramp_core STATIC ${RAMP_CORE_SOURCES})
target_include_directories(ramp_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ramp_core PUBLIC Eigen3::Eigen TBB::tbb PRIVATE ramp_options)
target_compile_features(ramp_core PUBLIC cxx_std_20)
