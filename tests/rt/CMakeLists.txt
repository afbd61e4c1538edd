set(rt_libs ramp_rt)
ramp_add_test(NAME test_spsc_ring SOURCES test_spsc_ring.cc LIBS ${rt_libs} LABELS "tsan;cross")
ramp_add_test(NAME test_mailbox SOURCES test_mailbox.cc LIBS ${rt_libs} LABELS "tsan;cross")
ramp_add_test(NAME test_channel SOURCES test_channel.cc LIBS ${rt_libs} LABELS "tsan;cross")
ramp_add_test(NAME test_latency_histogram SOURCES test_latency_histogram.cc LIBS ${rt_libs}
              LABELS "tsan;cross")
ramp_add_test(NAME test_cyclic_thread SOURCES test_cyclic_thread.cc LIBS ${rt_libs}
              LABELS "tsan;cross")
ramp_add_test(NAME test_thread_setup SOURCES test_thread_setup.cc LIBS ${rt_libs} LABELS "tsan;cross")
ramp_add_test(NAME test_phase_lock SOURCES test_phase_lock.cc LIBS ${rt_libs} LABELS "tsan;cross")
ramp_add_test(NAME test_counter SOURCES test_counter.cc LIBS ${rt_libs} LABELS "tsan;cross")
ramp_add_test(NAME test_cpu_dma_latency SOURCES test_cpu_dma_latency.cc LIBS ${rt_libs}
              LABELS "cross")
# TBB is not built with TSan: its workers' set-up is tested natively only.
ramp_add_test(NAME test_tbb_worker_setup SOURCES test_tbb_worker_setup.cc LIBS ramp_rt_tbb
              LABELS "cross")
ramp_add_test(NAME test_allocation_counter SOURCES test_allocation_counter.cc
              LIBS ${rt_libs} ramp_rt_allocation_counter LABELS "cross")
ramp_add_test(NAME test_stage_timer SOURCES test_stage_timer.cc
              LIBS ${rt_libs} ramp_rt_allocation_counter LABELS "cross")
ramp_add_test(NAME test_mapped_ring SOURCES test_mapped_ring.cc
              LIBS ${rt_libs} ramp_rt_allocation_counter LABELS "cross")
ramp_add_bench(NAME bench_rt SOURCES bench_rt.cc LIBS ${rt_libs})
# scripts/results: its table against docs/results, and one brief rt benchmark
# written with its command, machine, date and commit into a temporary
# results directory (native builds with the benchmarks).
if(TARGET bench_rt AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME test_results_script
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/results_script.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(test_results_script PROPERTIES LABELS "unit" TIMEOUT 120)
endif()
