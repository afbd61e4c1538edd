# Mapping core tests (cross: also under qemu-aarch64), the CLI test and the benchmark.
# Under qemu-aarch64 60 s alone, and past 300 s beside the planner's qemu tests
# at load 11 on the shared 2-core box (measured).
ramp_add_test(NAME test_map_core
  SOURCES test_grid_window.cc test_map_scenes.cc test_map_shadow.cc test_map_robustness.cc
          test_map_alloc.cc
          test_ground_real.cc
  LIBS ramp_core_map ramp_rt_allocation_counter LABELS "cross" TIMEOUT 900)
# The terrain layers' block stage on its own (its header is private to core/map).
ramp_add_test(NAME test_map_lane_normals SOURCES test_lane_normals.cc LIBS ramp_core_map
              LABELS "cross")
target_include_directories(test_map_lane_normals PRIVATE ${PROJECT_SOURCE_DIR}/core/src/map)
if(TARGET ramp_app)
  ramp_add_test(NAME test_cmd_map SOURCES test_cmd_map.cc LIBS ramp_app)
endif()
ramp_add_bench(NAME bench_map SOURCES bench_map.cc LIBS ramp_core_map)
