# ramp-sim, the MuJoCo test bench: scenarios, physics and outcomes, the
# simulated LiDAR read back by the robot's own decoder, and whole SIL trials.
if(NOT TARGET ramp_sim)
  return()
endif()
ramp_add_test(NAME test_sim_scenario SOURCES test_scenario.cc LIBS ramp_sim)
ramp_add_test(NAME test_sim_vehicle SOURCES test_vehicle.cc LIBS ramp_sim)
ramp_add_test(NAME test_sim_lidar SOURCES test_lidar.cc LIBS ramp_sim)
ramp_add_test(NAME test_sim_sil SOURCES test_sil.cc LIBS ramp_sim LABELS e2e TIMEOUT 600)
ramp_add_test(NAME test_sim_experiment SOURCES test_experiment.cc LIBS ramp_sim LABELS e2e)
# The scenario loader parses files a user writes: a fuzz target, seeded from
# the shipped scenarios (corpus in fuzz/corpus/fuzz_sim_scenario/).
ramp_add_fuzzer(NAME fuzz_sim_scenario SOURCES fuzz/fuzz_scenario.cc LIBS ramp_sim RUNS 20000
                MAX_LEN 8192 SEEDS ${PROJECT_SOURCE_DIR}/config/scenarios)
# Hardware in the loop: ramp run as a child process, real time, on loopback
# (UDP, the CAN socket transport, DDS). Native build only (skips itself under
# sanitizers). A trial under a minute.
ramp_add_test(NAME test_sim_hil SOURCES test_hil.cc LIBS ramp_sim LABELS e2e hil TIMEOUT 180)
if(TARGET test_sim_hil)
  add_dependencies(test_sim_hil ramp)
endif()
if(TEST test_sim_hil)
  # Real time: alone on the machine, so other tests do not make it late.
  set_tests_properties(test_sim_hil PROPERTIES RUN_SERIAL TRUE)
endif()
