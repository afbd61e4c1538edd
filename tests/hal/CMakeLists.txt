# hal tests: decoders against the real captures, pcap, UDP, CAN, fuzzers, the
# real-kernel SocketCAN run and the benchmarks.
ramp_add_test(NAME test_hal_velodyne SOURCES test_velodyne.cc LIBS ramp_hal LABELS "cross")
ramp_add_test(NAME test_hal_ouster SOURCES test_ouster.cc LIBS ramp_hal LABELS "cross")
ramp_add_test(NAME test_hal_pcap SOURCES test_pcap.cc LIBS ramp_hal LABELS "cross")
if(TARGET ramp_app)
  ramp_add_test(NAME test_hal_driver SOURCES test_driver.cc LIBS ramp_hal ramp_app)
endif()
ramp_add_test(NAME test_hal_udp SOURCES test_udp.cc LIBS ramp_hal Threads::Threads LABELS "tsan")
ramp_add_test(NAME test_hal_can SOURCES test_can.cc LIBS ramp_hal Threads::Threads LABELS "cross")
