ramp_add_test(NAME test_settings SOURCES test_settings.cc LIBS ramp_app)
ramp_add_test(NAME test_settings_malformed SOURCES test_settings_malformed.cc LIBS ramp_app)
ramp_add_test(NAME test_settings_safety SOURCES test_settings_safety.cc LIBS ramp_app)
ramp_add_test(NAME test_image_io SOURCES test_image_io.cc LIBS ramp_app)
ramp_add_test(NAME test_cloud_reader SOURCES test_cloud_reader.cc LIBS ramp_app)
# The MCAP recording (app/record): records, indexes, files, definitions, CDR.
find_package(ZLIB REQUIRED)
ramp_add_test(NAME test_mcap_writer SOURCES test_mcap_writer.cc LIBS ramp_app ZLIB::ZLIB ${ZSTD_LIBRARY})
ramp_add_test(NAME test_record SOURCES test_record.cc LIBS ramp_app)
# The Foxglove layout (docs/foxglove/ramp.json) against the topics ramp publishes,
# and the terrain as the Grid it draws.
ramp_add_test(NAME test_foxglove_layout SOURCES test_foxglove_layout.cc LIBS ramp_app)
ramp_add_test(NAME test_ros_convert SOURCES test_ros_convert.cc LIBS ramp_app)

# The binary's own surface: help, version, check-config on good and bad files.
# The version, the shipped configs, a replay and the interop test (cross
# label) also run the arm64 binary under qemu in the cross build: add_test
# runs a target through CMAKE_CROSSCOMPILING_EMULATOR, and the scripts are
# handed RAMP_RUN, a wrapper doing the same.
if(CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
  set(RAMP_RUN ${CMAKE_BINARY_DIR}/tests/ramp-emulated)
  file(GENERATE OUTPUT ${RAMP_RUN}
       CONTENT "#!/bin/sh\nexec ${emulator} $<TARGET_FILE:ramp> \"$@\"\n"
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
else()
  set(RAMP_RUN $<TARGET_FILE:ramp>)
endif()
add_test(NAME cli_help COMMAND ramp --help)
set_tests_properties(cli_help PROPERTIES LABELS "unit;e2e" PASS_REGULAR_EXPRESSION "check-config")
add_test(NAME cli_version COMMAND ramp --version)
set_tests_properties(cli_version PROPERTIES LABELS "unit;e2e;cross"
                     PASS_REGULAR_EXPRESSION "ramp [0-9]+\\.[0-9]+")
foreach(cfg warthog husky sim)
  add_test(NAME cli_check_config_${cfg} COMMAND ramp check-config ${PROJECT_SOURCE_DIR}/config/${cfg}.yaml)
  set_tests_properties(cli_check_config_${cfg} PROPERTIES LABELS "unit;e2e;cross"
                       PASS_REGULAR_EXPRESSION "valid")
endforeach()
add_test(NAME cli_replay_counters
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_replay_counters.sh ${RAMP_RUN}
                 ${PROJECT_SOURCE_DIR} ${RAMP_SHARED_DIR})
set_tests_properties(cli_replay_counters PROPERTIES LABELS "unit;e2e;cross" TIMEOUT 120
  SKIP_RETURN_CODE 77
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml")
add_test(NAME cli_check_config_bad
         COMMAND ramp check-config ${CMAKE_CURRENT_SOURCE_DIR}/data/bad.yaml)
set_tests_properties(cli_check_config_bad PROPERTIES LABELS "unit;e2e" WILL_FAIL TRUE)
add_test(NAME cli_check_config_bad_names_key
         COMMAND ramp check-config ${CMAKE_CURRENT_SOURCE_DIR}/data/bad.yaml)
set_tests_properties(cli_check_config_bad_names_key PROPERTIES LABELS "unit;e2e"
                     PASS_REGULAR_EXPRESSION "map\\.resolutoin_m: unknown key")
# A complex key (found by the fuzzer): a clean report with its place, not an abort.
add_test(NAME cli_check_config_complex_key
         COMMAND ramp check-config ${CMAKE_CURRENT_SOURCE_DIR}/data/complex_key.yaml)
set_tests_properties(cli_check_config_complex_key PROPERTIES LABELS "unit;e2e"
                     PASS_REGULAR_EXPRESSION "top level: found a key <a list> \\(line 1, column 3\\)")
# The parameter reference is the schema's own output, and the docs' links hold.
add_test(NAME docs_parameters_current
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/docs --check $<TARGET_FILE:ramp>)
set_tests_properties(docs_parameters_current PROPERTIES LABELS "unit" TIMEOUT 60)
# Every subcommand's --help (exit 0, every flag listed) and usage errors (exit
# 2, the flag named with what it wants).
add_test(NAME cli_usage COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_usage.sh $<TARGET_FILE:ramp>)
set_tests_properties(cli_usage PROPERTIES LABELS "unit;e2e" TIMEOUT 60)
ramp_add_test(NAME test_control_task SOURCES test_control_task.cc LIBS ramp_app LABELS "tsan")
ramp_add_test(NAME test_stack_replay SOURCES test_stack_replay.cc LIBS ramp_app LABELS "tsan;e2e"
              TIMEOUT 120)
add_test(NAME cli_signal_shutdown
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_signal_shutdown.sh $<TARGET_FILE:ramp> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_signal_shutdown PROPERTIES LABELS "unit;e2e" TIMEOUT 60)

# Fuzzers for the parsers of the app layer: the configuration loader and the
# files the offline tools read (corpora in fuzz/corpus/, from the shipped
# configs and test files).
ramp_add_fuzzer(NAME fuzz_app_settings SOURCES fuzz/fuzz_settings.cc LIBS ramp_app RUNS 30000
                MAX_LEN 8192 SEEDS ${PROJECT_SOURCE_DIR}/config)
ramp_add_fuzzer(NAME fuzz_app_file_readers SOURCES fuzz/fuzz_file_readers.cc LIBS ramp_app
                RUNS 30000 MAX_LEN 4096)

# Odometry and goals in, telemetry out (issue 10): the pose history (TSan
# stress test), the input checks and decoders, and the DDS loopback test.
ramp_add_test(NAME test_pose_history SOURCES test_pose_history.cc LIBS ramp_app LABELS "tsan")
ramp_add_test(NAME test_dds_inputs SOURCES test_dds_inputs.cc LIBS ramp_app)
# The transform tree (/tf, /tf_static): chains, interpolation, every refusal.
ramp_add_test(NAME test_tf_buffer SOURCES test_tf_buffer.cc LIBS ramp_app)
# Goals outside odom: transformed by the input gate or refused with the reason;
# the tf readers over DDS on loopback (tf_static transient local).
ramp_add_test(NAME test_goal_frames SOURCES test_goal_frames.cc LIBS ramp_app TIMEOUT 60)
# The odometry jump check: allowance, hold and release, NaN and out-of-order samples.
ramp_add_test(NAME test_odom_jump SOURCES test_odom_jump.cc LIBS ramp_app)
ramp_add_test(NAME test_drive_judge SOURCES test_drive_judge.cc LIBS ramp_app)
ramp_add_test(NAME test_drive_faults SOURCES test_drive_faults.cc LIBS ramp_app)
ramp_add_test(NAME test_mapper_gaps SOURCES test_mapper_gaps.cc LIBS ramp_app)
# The binary now opens a DDS participant: keep its traffic on loopback.
set_tests_properties(cli_signal_shutdown PROPERTIES ENVIRONMENT
                     "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml")
# Seeds: fuzz/corpus/fuzz_app_dds_inputs/ (odometry sequences, goals, cancel).
ramp_add_fuzzer(NAME fuzz_app_dds_inputs SOURCES fuzz/fuzz_dds_inputs.cc LIBS ramp_app RUNS 60000)
# The control cycle on random sequences of inputs, wheel faults and clock
# steps (commands within limits, a stop with any fault, no resume without
# re-arm). Seeds: fuzz/corpus/fuzz_app_control_task/.
ramp_add_fuzzer(NAME fuzz_app_control_task SOURCES fuzz/fuzz_control_task.cc LIBS ramp_app
                RUNS 1000 MAX_LEN 1600)  # ~10 runs/s under ASan: 100 s
# Two odometry writers over DDS: the second is refused (dds.odom_writer_policy).
ramp_add_test(NAME test_odom_writers SOURCES test_odom_writers.cc LIBS ramp_app TIMEOUT 60)
# Both pick their DDS domain as 130 + pid % 60: never at the same time, so a
# shared domain cannot put one test's writers in the other's counts.
set_tests_properties(test_goal_frames test_odom_writers PROPERTIES RESOURCE_LOCK dds_domains_130)
ramp_add_test(NAME test_dds_e2e SOURCES test_dds_e2e.cc LIBS ramp_app LABELS "e2e" TIMEOUT 120)
target_compile_definitions(test_dds_e2e PRIVATE RAMP_BINARY="$<TARGET_FILE:ramp>")
add_dependencies(test_dds_e2e ramp)
# ramp top in a real terminal (tmux) against a running replay.
add_test(NAME cli_top COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_top.sh $<TARGET_FILE:ramp>
                              ${PROJECT_SOURCE_DIR} ${RAMP_SHARED_DIR})
set_tests_properties(cli_top PROPERTIES LABELS "unit;e2e" TIMEOUT 90 SKIP_RETURN_CODE 77
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml")
# The allocation counter replaces global operator new, as TSan's runtime does:
# the no-allocation checks of these two tsan-labelled tests run without TSan.
if(NOT RAMP_SANITIZE MATCHES "thread")
  foreach(t test_pose_history test_control_task test_tf_buffer)
    target_link_libraries(${t} PRIVATE ramp_rt_allocation_counter)
    target_compile_definitions(${t} PRIVATE RAMP_COUNTS_ALLOCATIONS=1)
  endforeach()
endif()
# DDS benchmarks: the status hand-off (allocations counted) and the
# publish-to-receive latency of map and status on loopback.
ramp_add_bench(NAME bench_dds SOURCES bench_dds.cc LIBS ramp_app ramp_rt_allocation_counter)
# The control cycle of a robot config beside its safety checks alone.
ramp_add_bench(NAME bench_fault_checks SOURCES bench_fault_checks.cc LIBS ramp_app)
# Independent JS implementations (tests/interop, pinned, installed by
# scripts/setup) against the running binary:
#   interop_foxglove_ros2: @foxglove/ros2 takes the map, plan, status and
#     diagnostics and publishes odometry, /tf, /tf_static and goals (a goal in map taken
#     transformed into odom; recorded, then read back);
#   interop_mcap_record: a replay recorded with --record, every file read by
#     @mcap/core and every message decoded by @foxglove/rosmsg2-serialization.
find_program(RAMP_NODE node)
foreach(test_script interop_foxglove_ros2:ramp_interop.js interop_mcap_record:mcap_check.js)
  string(REPLACE ":" ";" parts ${test_script})
  list(GET parts 0 name)
  list(GET parts 1 script)
  if(RAMP_NODE)
    add_test(NAME ${name} COMMAND ${RAMP_NODE} ${PROJECT_SOURCE_DIR}/tests/interop/${script}
                                  ${RAMP_RUN} ${PROJECT_SOURCE_DIR} ${RAMP_SHARED_DIR})
  else()
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "node not found: scripts/setup installs it")
    set_tests_properties(${name} PROPERTIES WILL_FAIL TRUE)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "unit;e2e;cross" TIMEOUT 90 SKIP_RETURN_CODE 77
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml")
endforeach()

# Drives stop when ramp dies (issue 11): fake CiA 402 drives in their own
# process on the seqpacket CAN transport, `kill -9` of a driving ramp.
add_executable(fake_drives fake_drives.cc)
target_link_libraries(fake_drives PRIVATE ramp_app ramp_options)
set_target_properties(fake_drives PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
# Whole-binary real-time runs: the robot must drive for a few seconds of a
# replay. Under the sanitizers a plan takes ~0.6 s (measured, ASan -O1), so
# the robot never drives and the checks mean nothing: native build only,
# as the HIL tests.
if(NOT RAMP_SANITIZE)
  add_test(NAME cli_kill_standstill
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_kill_standstill.sh $<TARGET_FILE:ramp>
                   $<TARGET_FILE:fake_drives> ${PROJECT_SOURCE_DIR} ${RAMP_SHARED_DIR})
  set_tests_properties(cli_kill_standstill PROPERTIES LABELS "unit;e2e" TIMEOUT 90
                       SKIP_RETURN_CODE 77)
  # SIGTERM ramps the wheels down at watchdog.stop_decel_mps2, then Shutdown.
  add_test(NAME cli_sigterm_ramp_down
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_sigterm_ramp_down.sh $<TARGET_FILE:ramp>
                   $<TARGET_FILE:fake_drives> ${PROJECT_SOURCE_DIR} ${RAMP_SHARED_DIR})
  set_tests_properties(cli_sigterm_ramp_down PROPERTIES LABELS "unit;e2e" TIMEOUT 90
                       SKIP_RETURN_CODE 77)
  add_test(NAME cli_kill_recorder
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_kill_recorder.sh $<TARGET_FILE:ramp>
                   ${PROJECT_SOURCE_DIR} ${RAMP_SHARED_DIR})
  set_tests_properties(cli_kill_recorder PROPERTIES LABELS "unit;e2e" TIMEOUT 90
                       SKIP_RETURN_CODE 77)
endif()
# scripts/bench e2e / soak: the whole stack on a looped capture (not a test).
add_executable(bench_e2e bench_e2e.cc)
target_link_libraries(bench_e2e PRIVATE ramp_app ramp_options)
set_target_properties(bench_e2e PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# scripts/bench record: the stack with DDS, without and with recording (not a test).
add_executable(bench_record bench_record.cc)
target_link_libraries(bench_record PRIVATE ramp_app ramp_options)
set_target_properties(bench_record PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Native build only, as cli_kill_standstill above.
if(NOT RAMP_SANITIZE)
  add_test(NAME cli_exit_codes
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_codes.sh $<TARGET_FILE:ramp>
                   $<TARGET_FILE:fake_drives> ${PROJECT_SOURCE_DIR} ${RAMP_SHARED_DIR})
  set_tests_properties(cli_exit_codes PROPERTIES LABELS "unit;e2e" TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
# DDS Security (docs/safety.md "Authenticated DDS"): the dds.security checks,
# and end to end the binary with its identity against permitted, forged,
# unauthenticated (Cyclone and @foxglove/ros2) participants; keys made by
# scripts/security into a temporary directory.
ramp_add_test(NAME test_dds_security_config SOURCES test_dds_security_config.cc LIBS ramp_app)
ramp_add_test(NAME test_dds_security SOURCES test_dds_security.cc LIBS ramp_app LABELS "e2e"
              TIMEOUT 120)
target_compile_definitions(test_dds_security PRIVATE RAMP_BINARY="$<TARGET_FILE:ramp>")
if(RAMP_NODE)
  target_compile_definitions(test_dds_security PRIVATE RAMP_NODE="${RAMP_NODE}")
endif()
add_dependencies(test_dds_security ramp)
# One identity per process (Cyclone 0.10 gives every secure participant of a
# process the first one's permissions).
add_executable(dds_security_peer dds_security_peer.cc)
target_link_libraries(dds_security_peer PRIVATE ramp_app ramp_options)
set_target_properties(dds_security_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_compile_definitions(test_dds_security PRIVATE RAMP_PEER="$<TARGET_FILE:dds_security_peer>")
add_dependencies(test_dds_security dds_security_peer)
