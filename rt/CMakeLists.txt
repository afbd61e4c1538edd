# rt: the generic real-time runtime (cyclic threads, lock-free hand-off,
# thread and memory set-up). Knows nothing about robots: links only pthreads.
file(GLOB_RECURSE RAMP_RT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(ramp_rt STATIC ${RAMP_RT_SOURCES})
target_include_directories(ramp_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ramp_rt PUBLIC Threads::Threads PRIVATE ramp_options)
target_compile_features(ramp_rt PUBLIC cxx_std_20)

# Test support: counting global operator new (see allocation_counter.hpp).
# An OBJECT library so the replacement always wins at link time.
add_library(ramp_rt_allocation_counter OBJECT counting_new/counting_new.cc)
target_include_directories(ramp_rt_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ramp_rt_allocation_counter PRIVATE ramp_options)

# TBB workers' real-time set-up (a task_scheduler_observer): its own target
# so that ramp_rt stays pthreads-only; linked by whoever owns a TBB arena.
add_library(ramp_rt_tbb STATIC tbb/tbb_worker_setup.cc)
target_include_directories(ramp_rt_tbb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tbb/include)
target_link_libraries(ramp_rt_tbb PUBLIC ramp_rt TBB::tbb PRIVATE ramp_options)
