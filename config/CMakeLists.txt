# What the packages put on the robot computer besides the binaries
# (cmake/packaging.cmake): the unit, the system user, the udev rule, and the
# configs under /etc/ramp, which the package marks as conffiles (dpkg keeps an
# integrator's edits across upgrades).
install(FILES ramp.service DESTINATION /lib/systemd/system COMPONENT ramp)
install(FILES system/60-ramp.rules DESTINATION /lib/udev/rules.d COMPONENT ramp)
install(FILES system/ramp.sysusers DESTINATION lib/sysusers.d RENAME ramp.conf COMPONENT ramp)

# ramp_conffile(FILE [NAME]): FILE installed as /etc/ramp/NAME (default: its
# own name) and listed in the package's conffiles.
set(RAMP_CONFFILES "")
function(ramp_conffile file)
  get_filename_component(name ${file} NAME)
  if(ARGC GREATER 1)
    set(name ${ARGV1})
  endif()
  install(FILES ${file} DESTINATION /etc/ramp RENAME ${name} COMPONENT ramp)
  set(RAMP_CONFFILES ${RAMP_CONFFILES} /etc/ramp/${name} PARENT_SCOPE)
endfunction()
ramp_conffile(warthog.yaml)
ramp_conffile(husky.yaml)
ramp_conffile(system/ramp.env)
ramp_conffile(cyclonedds-loopback.xml cyclonedds.xml)
string(JOIN "\n" conffiles ${RAMP_CONFFILES})
file(WRITE ${CMAKE_BINARY_DIR}/deb/ramp/conffiles "${conffiles}\n")

# The bench's inputs, for ramp-sim's package: the simulated Warthog's config and
# the scenarios, in the source tree's layout (a scenario names its robot config
# as config/sim.yaml), e.g. /usr/share/ramp-sim/config/scenarios/hill30.yaml.
if(TARGET ramp-sim)
  install(FILES sim.yaml cyclonedds-loopback.xml DESTINATION share/ramp-sim/config COMPONENT sim)
  install(DIRECTORY scenarios DESTINATION share/ramp-sim/config COMPONENT sim)
endif()
