# Planner tests: pure core (cross label: they also run under qemu-aarch64).
ramp_add_test(NAME test_plan_cost_terms SOURCES test_cost_terms.cc LIBS ramp_core_plan
              LABELS "cross")
# ~1.5 s native, ~25 s under ASan, 3-5 min under qemu-aarch64 (GCC does not vectorise the
# rollouts there): hence the long timeout.
ramp_add_test(NAME test_plan_behaviour SOURCES test_behaviour.cc LIBS ramp_core
              LABELS "cross" TIMEOUT 1200)
# The unknown-space behaviour of the shipped reading (docs/planner.md): 9 tests, 9-15 s
# native, 650 s under qemu-aarch64 measured on the shared 2-core box at load 12 (the same
# values as native, to the printed digit).
ramp_add_test(NAME test_plan_unknown_space SOURCES test_unknown_space.cc LIBS ramp_core
              LABELS "cross" TIMEOUT 1200)
# Not labelled tsan: Debian's libtbb is not instrumented, so TSan reports false races
# inside TBB's partitioner (74 of them, none in planner code).
ramp_add_test(NAME test_plan_determinism SOURCES test_determinism.cc LIBS ramp_core_plan
              LABELS "cross")
ramp_add_test(NAME test_plan_no_alloc SOURCES test_no_alloc.cc LIBS ramp_core_plan ramp_rt_allocation_counter
              LABELS "cross")
ramp_add_test(NAME test_plan_params SOURCES test_params.cc LIBS ramp_core
              LABELS "cross")
ramp_add_test(NAME test_plan_slope_turns SOURCES test_slope_turns.cc LIBS ramp_core_plan
              LABELS "cross")
# The planner, its kernel alone and the ideal fused kernel (bench_kernel.cc), one binary.
ramp_add_bench(NAME bench_planner SOURCES bench_planner.cc bench_kernel.cc LIBS ramp_core_plan TBB::tbb)
if(TARGET bench_planner)
  target_include_directories(bench_planner PRIVATE ${PROJECT_SOURCE_DIR}/core/src/plan)
endif()

# The `ramp plan` command end to end (needs the app; not in the cross build).
if(TARGET ramp_app)
  ramp_add_test(NAME test_cmd_plan SOURCES test_cmd_plan.cc LIBS ramp_app)
endif()

# Prints the reading x alpha table of docs/planner.md (a tool, not a test).
if(NOT CMAKE_CROSSCOMPILING)
  add_executable(plan_reading_table plan_reading_table.cc)
  target_link_libraries(plan_reading_table PRIVATE ramp_core ramp_options)
endif()
# A rock seen late ahead of a fast robot, driven cycle by cycle (docs/planner.md "Rocks seen late").
ramp_add_test(NAME test_plan_rock_ahead SOURCES test_rock_ahead.cc LIBS ramp_core
              LABELS "cross")
# The footprint's corner circles: the distance field and the rollouts they stop.
ramp_add_test(NAME test_plan_footprint_corners SOURCES test_footprint_corners.cc LIBS ramp_core_plan
              LABELS "cross")
ramp_add_test(NAME test_plan_crest_rules SOURCES test_crest_rules.cc LIBS ramp_core_plan
              LABELS "cross")
# The braking limits: level ground, the stop constraint, down a slope.
ramp_add_test(NAME test_plan_braking SOURCES test_braking.cc LIBS ramp_core_plan
              LABELS "cross")
# The kernel's golden record (bit-identical plans across kernel refactors), with a
# digest per target (test_kernel_golden.cc). 189 plans: ~1 s native, ~10 s under
# ASan, ~35 s under qemu-aarch64, hence the long timeout.
ramp_add_test(NAME test_plan_kernel_golden SOURCES test_kernel_golden.cc LIBS ramp_core
              LABELS "cross" TIMEOUT 1200)
# The kernel's stages one at a time (their headers are private to core/plan).
ramp_add_test(NAME test_plan_kernel_stages SOURCES test_kernel_stages.cc LIBS ramp_core_plan
              LABELS "cross")
target_include_directories(test_plan_kernel_stages PRIVATE ${PROJECT_SOURCE_DIR}/core/src/plan)
