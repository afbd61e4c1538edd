# hal tests: decoders against the real captures, pcap, UDP, CAN, fuzzers, the
# real-kernel SocketCAN run and the benchmarks.
ramp_add_test(NAME test_hal_velodyne SOURCES test_velodyne.cc LIBS ramp_hal LABELS "cross")
ramp_add_test(NAME test_hal_velodyne_calibration SOURCES test_velodyne_calibration.cc LIBS ramp_hal
              LABELS "cross")
ramp_add_test(NAME test_hal_ouster SOURCES test_ouster.cc LIBS ramp_hal nlohmann_json::nlohmann_json
              LABELS "cross")
ramp_add_test(NAME test_hal_pcap SOURCES test_pcap.cc LIBS ramp_hal LABELS "cross")
if(TARGET ramp_app)
  ramp_add_test(NAME test_hal_driver SOURCES test_driver.cc LIBS ramp_hal ramp_app)
endif()
ramp_add_test(NAME test_hal_udp SOURCES test_udp.cc LIBS ramp_hal Threads::Threads LABELS "tsan")
ramp_add_test(NAME test_hal_can SOURCES test_can.cc LIBS ramp_hal Threads::Threads LABELS "cross")
ramp_add_test(NAME test_hal_can_faults SOURCES test_can_faults.cc LIBS ramp_hal Threads::Threads
              LABELS "cross")
ramp_add_test(NAME test_hal_can_feedback SOURCES test_can_feedback.cc LIBS ramp_hal Threads::Threads
              LABELS "cross")
ramp_add_test(NAME test_hal_can_commissioning SOURCES test_can_commissioning.cc LIBS ramp_hal
              LABELS "cross")
# The robot's systemd unit (config/ramp.service): systemd-analyze verify, its
# real-time promises and its hardening; skips where systemd-analyze is not installed.
add_test(NAME test_systemd_unit COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify_systemd_unit.sh
                                        ${PROJECT_SOURCE_DIR}/config/ramp.service ${PROJECT_SOURCE_DIR})
set_tests_properties(test_systemd_unit PROPERTIES LABELS "unit" SKIP_RETURN_CODE 77 TIMEOUT 60)

# libFuzzer targets (RAMP_FUZZ=ON): each replays its checked-in corpus
# (fuzz/corpus/<name>/), its regressions and the real captures, then a fixed
# number of mutations from a fixed seed (tests/CMakeLists.txt). RUNS keeps the
# whole fuzz stage at about 3 minutes on 2 cores under ASan.
set(LIDAR ${RAMP_SHARED_DIR}/data/lidar)
ramp_add_fuzzer(NAME fuzz_hal_velodyne SOURCES fuzz/fuzz_velodyne.cc LIBS ramp_hal RUNS 20000
                MAX_LEN 8192
                SEEDS ${LIDAR}/extra ${LIDAR}/nebula_vlp16_from_db3.pcap
                      ${LIDAR}/mrpt_sample_velodyne_hdl32.pcap ${LIDAR}/nebula_vlp32_from_db3.pcap)
ramp_add_fuzzer(NAME fuzz_hal_ouster SOURCES fuzz/fuzz_ouster.cc LIBS ramp_hal RUNS 30000
                MAX_LEN 32768
                SEEDS ${LIDAR}/ouster_OS-1-32-G_v2.1.1_1024x10_legacy.pcap
                      ${LIDAR}/ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.pcap)
ramp_add_fuzzer(NAME fuzz_hal_pcap SOURCES fuzz/fuzz_pcap.cc LIBS ramp_hal RUNS 60000
                MAX_LEN 8192
                SEEDS ${LIDAR}/extra ${LIDAR}/mrpt_sample_velodyne_vlp16_gps.pcap
                      ${LIDAR}/ouster_OS-1-32-G_v2.1.1_1024x10_legacy.pcap)
# The live path: datagrams over loopback UDP sockets into the receiver, the
# driver's allowlist and routing, decoder and slicer (sockets per input:
# fewer runs).
ramp_add_fuzzer(NAME fuzz_hal_udp SOURCES fuzz/fuzz_udp.cc LIBS ramp_hal RUNS 2000 MAX_LEN 16384
                SEEDS ${LIDAR}/mrpt_sample_velodyne_vlp16_gps.pcap ${LIDAR}/nebula_vlp32_from_db3.pcap)
ramp_add_fuzzer(NAME fuzz_hal_can SOURCES fuzz/fuzz_can.cc LIBS ramp_hal RUNS 40000 MAX_LEN 512)
ramp_add_fuzzer(NAME fuzz_hal_config SOURCES fuzz/fuzz_config.cc LIBS ramp_hal RUNS 40000
                MAX_LEN 16384
                SEEDS ${LIDAR}/ouster_OS-1-32-G_v2.1.1_1024x10_legacy.json
                      ${LIDAR}/ouster_OS-2-128-U1_v2.3.0_1024x10_RNG19.json ${LIDAR}/ref/calib)

# The real-kernel SocketCAN test (label kernel): a static check binary built
# from the CAN sources and the HIL bench's simulated drives
# (app/sim/can_drives.cc, no MuJoCo), run in Debian's kernel under
# qemu-system-x86_64. It
# skips (77) where the kernel image, modules or qemu are missing.
if(NOT CMAKE_CROSSCOMPILING AND NOT RAMP_SANITIZE AND NOT RAMP_FUZZ)
  file(GLOB RAMP_HAL_CAN_SOURCES ${PROJECT_SOURCE_DIR}/hal/src/can/*.cc)
  add_executable(socketcan_check kernel/socketcan_check.cc ${RAMP_HAL_CAN_SOURCES}
                                 ${PROJECT_SOURCE_DIR}/app/sim/can_drives.cc)
  target_include_directories(socketcan_check PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/hal/include
                                                     ${PROJECT_SOURCE_DIR}/core/include
                                                     ${PROJECT_SOURCE_DIR}/rt/include)
  # Generic x86-64, not ramp_options' -march=native: qemu's TCG CPU has no AVX-512.
  target_compile_features(socketcan_check PRIVATE cxx_std_20)
  target_compile_options(socketcan_check PRIVATE -Wall -Wextra -march=x86-64)
  target_link_options(socketcan_check PRIVATE -static)
  set_target_properties(socketcan_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME test_hal_socketcan_kernel
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kernel/run_socketcan_qemu.sh
                   $<TARGET_FILE:socketcan_check> ${CMAKE_CURRENT_BINARY_DIR}/qemu-socketcan)
  set_tests_properties(test_hal_socketcan_kernel PROPERTIES LABELS "kernel" SKIP_RETURN_CODE 77
                       TIMEOUT 300)
endif()

ramp_add_bench(NAME bench_hal SOURCES bench_hal.cc LIBS ramp_hal Threads::Threads)
