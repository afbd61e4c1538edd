# ramp-sim, the MuJoCo test bench: scenarios, physics and outcomes, the
# simulated LiDAR read back by the robot's own decoder, and whole SIL trials.
# The demo's picture and animation scripts on a tiny recording (Python, Debian's
# interpreter where python3-matplotlib installs; needs no MuJoCo), and its MCAP
# pictures on a short replay's recording: seconds, in the plain build only.
if(NOT RAMP_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME test_sim_animate COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_animate.py)
  set_tests_properties(test_sim_animate PROPERTIES LABELS "unit" SKIP_RETURN_CODE 77 TIMEOUT 120)
  # The MCAP pictures and their reader on a replay recorded with --record.
  add_test(NAME test_sim_trial_mcap
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_trial_mcap.py $<TARGET_FILE:ramp>
                   ${PROJECT_SOURCE_DIR} ${RAMP_SHARED_DIR})
  set_tests_properties(test_sim_trial_mcap PROPERTIES LABELS "unit;e2e" SKIP_RETURN_CODE 77 TIMEOUT 120
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml")
endif()
if(NOT TARGET ramp_sim)
  return()
endif()
ramp_add_test(NAME test_sim_scenario SOURCES test_scenario.cc LIBS ramp_sim)
ramp_add_test(NAME test_sim_family SOURCES test_family.cc LIBS ramp_sim)
ramp_add_test(NAME test_sim_terrain SOURCES test_terrain.cc LIBS ramp_sim)
ramp_add_test(NAME test_sim_vehicle SOURCES test_vehicle.cc LIBS ramp_sim)
ramp_add_test(NAME test_sim_lidar SOURCES test_lidar.cc LIBS ramp_sim)
# test_sim_sil is split into one ctest entry a trial group: under ASan a
# simulated second costs about 18 s of wall time, and the five trials together
# (about 600 s) ran past one entry's timeout on CI's machine.
ramp_add_test(NAME test_sim_sil SOURCES test_sil.cc LIBS ramp_sim LABELS e2e TIMEOUT 600)
set_property(TEST test_sim_sil APPEND PROPERTY ENVIRONMENT "GTEST_FILTER=SimSil.PipelineDrives*")
add_test(NAME test_sim_sil_determinism COMMAND test_sim_sil)
set_tests_properties(test_sim_sil_determinism PROPERTIES LABELS "unit;e2e" TIMEOUT 600
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml;GTEST_FILTER=SimSil.SameSeedSameTrial")
foreach(start 0 1 2)
  add_test(NAME test_sim_sil_restart_${start} COMMAND test_sim_sil)
  set_tests_properties(test_sim_sil_restart_${start} PROPERTIES LABELS "unit;e2e" TIMEOUT 600
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml;GTEST_FILTER=FromTheFoot/SimSilRestart.ClimbsUpTheSlopeFromRest/${start}")
endforeach()
add_test(NAME test_sim_sil_plateau_view COMMAND test_sim_sil)
set_tests_properties(test_sim_sil_plateau_view PROPERTIES LABELS "unit;e2e" TIMEOUT 600
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml;GTEST_FILTER=SimSil.RaytracingClearsTheHiddenPlateauFromTheRunUp")
# The experiment's bookkeeping on trials a few simulated seconds long (a run
# is killed: ramp-sim as a child process) and ramp-sim's command line.
ramp_add_test(NAME test_sim_experiment SOURCES test_experiment.cc test_cli.cc LIBS ramp_sim
              LABELS e2e)
add_dependencies(test_sim_experiment ramp-sim)
target_compile_definitions(test_sim_experiment PRIVATE RAMP_SIM_BINARY="$<TARGET_FILE:ramp-sim>")
# The same experiment code as a Slurm job array (docs/cluster/experiment.sbatch)
# on a one-node Slurm cluster the script starts and stops; it skips
# where munge or Slurm is absent or cannot start. Native build only (under a
# sanitizer the trials alone take minutes).
if(NOT RAMP_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME test_sim_slurm_array
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array.sh $<TARGET_FILE:ramp-sim> ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_sim_slurm_array PROPERTIES LABELS "unit;e2e" SKIP_RETURN_CODE 77
                       TIMEOUT 180)
endif()
ramp_add_test(NAME test_sim_goal_handover SOURCES test_goal_handover.cc LIBS ramp_sim LABELS e2e)
# A dozen whole trials of the offroad family (~3 min native; skipped under sanitizers).
ramp_add_test(NAME test_sim_family_trials SOURCES test_family_trials.cc LIBS ramp_sim LABELS e2e
              TIMEOUT 1200)
# The scenario loader parses files a user writes: a fuzz target, seeded from
# the shipped scenarios (corpus in fuzz/corpus/fuzz_sim_scenario/).
ramp_add_fuzzer(NAME fuzz_sim_scenario SOURCES fuzz/fuzz_scenario.cc LIBS ramp_sim RUNS 20000
                MAX_LEN 8192 SEEDS ${PROJECT_SOURCE_DIR}/config/scenarios)
# So is the family loader and sampler (seeded from the shipped families).
ramp_add_fuzzer(NAME fuzz_sim_family SOURCES fuzz/fuzz_family.cc LIBS ramp_sim RUNS 5000
                MAX_LEN 8192 SEEDS ${PROJECT_SOURCE_DIR}/config/scenarios/families)
# The HIL bench's real-time pacing, validity verdict and --target-* options,
# without a trial (seconds).
ramp_add_test(NAME test_sim_hil_realtime SOURCES test_hil_realtime.cc LIBS ramp_sim)
# Hardware in the loop: ramp run as a child process, real time, on loopback
# (UDP, the CAN socket transport, DDS). Native build only (the real-time
# tests skip themselves under sanitizers). test_sim_hil: one trial (~10 s);
# test_sim_hil_drills: the seven fault drills on hill30, same binary (~55 s). Both
# run alone, so other tests do not make them late.
ramp_add_test(NAME test_sim_hil SOURCES test_hil.cc LIBS ramp_sim LABELS e2e hil TIMEOUT 180)
if(TEST test_sim_hil)
  add_dependencies(test_sim_hil ramp)
  set_property(TEST test_sim_hil APPEND PROPERTY ENVIRONMENT "GTEST_FILTER=SimHil.*")
  add_test(NAME test_sim_hil_drills COMMAND test_sim_hil)
  set_tests_properties(test_sim_hil_drills PROPERTIES LABELS "unit;e2e;hil;drill" TIMEOUT 300
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml;GTEST_FILTER=SimHilDrill.*")
  set_tests_properties(test_sim_hil test_sim_hil_drills PROPERTIES RUN_SERIAL TRUE)
  # ramp-sim hil --target-*: ramp and ramp-sim in two network namespaces
  # joined by a veth link (~15 s; skipped where namespaces cannot be made).
  if(NOT RAMP_SANITIZE)
    add_test(NAME test_sim_hil_netns
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_netns.sh $<TARGET_FILE:ramp-sim>
                     $<TARGET_FILE:ramp> ${PROJECT_SOURCE_DIR})
    set_tests_properties(test_sim_hil_netns PROPERTIES LABELS "e2e;hil" TIMEOUT 120
                         SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
  endif()
endif()
