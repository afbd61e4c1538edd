# ramp-sim, the MuJoCo test bench: scenarios, physics and outcomes, the
# simulated LiDAR read back by the robot's own decoder, and whole SIL trials.
if(NOT TARGET ramp_sim)
  return()
endif()
ramp_add_test(NAME test_sim_scenario SOURCES test_scenario.cc LIBS ramp_sim)
ramp_add_test(NAME test_sim_vehicle SOURCES test_vehicle.cc LIBS ramp_sim)
ramp_add_test(NAME test_sim_lidar SOURCES test_lidar.cc LIBS ramp_sim)
