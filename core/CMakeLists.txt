# core: pure algorithms (mapping, planning). Eigen and TBB only: no I/O, no
# clocks, no threads of its own beyond TBB's arena. Never include hal/, rt/ or DDS.
# One library per stage of the data flow (slices -> map -> plan); ramp_core is
# both, with what spans both (the pipeline presets: a map method and a planner
# reading each).
foreach(stage map plan)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${stage}/*.cc)
  if(srcs)
    add_library(ramp_core_${stage} STATIC ${srcs})
    target_include_directories(ramp_core_${stage} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(ramp_core_${stage} PUBLIC Eigen3::Eigen TBB::tbb PRIVATE ramp_options)
    target_compile_features(ramp_core_${stage} PUBLIC cxx_std_20)
  else()  # header-only so far
    add_library(ramp_core_${stage} INTERFACE)
    target_include_directories(ramp_core_${stage} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(ramp_core_${stage} INTERFACE Eigen3::Eigen TBB::tbb)
  endif()
endforeach()
add_library(ramp_core STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/pipeline_preset.cc)
target_link_libraries(ramp_core PUBLIC ramp_core_map ramp_core_plan PRIVATE ramp_options)
