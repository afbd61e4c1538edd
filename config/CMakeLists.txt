# What the packages put on the robot computer besides the binaries
# (cmake/packaging.cmake): the unit, the system user, the udev rule, and the
# configs under /etc/ramp, which the package marks as conffiles (dpkg keeps an
# integrator's edits across upgrades).
set(RAMP_CONFFILES_DIR /etc/ramp)
install(FILES warthog.yaml husky.yaml system/ramp.env DESTINATION ${RAMP_CONFFILES_DIR} COMPONENT ramp)
install(FILES cyclonedds-loopback.xml DESTINATION ${RAMP_CONFFILES_DIR} RENAME cyclonedds.xml
        COMPONENT ramp)
install(FILES ramp.service DESTINATION /lib/systemd/system COMPONENT ramp)
install(FILES system/60-ramp.rules DESTINATION /lib/udev/rules.d COMPONENT ramp)
install(FILES system/ramp.sysusers DESTINATION lib/sysusers.d RENAME ramp.conf COMPONENT ramp)
# The conffiles list, from the same names (dpkg wants absolute paths).
set(RAMP_CONFFILES warthog.yaml husky.yaml ramp.env cyclonedds.xml)
list(TRANSFORM RAMP_CONFFILES PREPEND ${RAMP_CONFFILES_DIR}/)
string(JOIN "\n" conffiles ${RAMP_CONFFILES})
file(WRITE ${CMAKE_BINARY_DIR}/deb/ramp/conffiles "${conffiles}\n")

# The bench's inputs, for ramp-sim's package: the simulated Warthog's config and
# the scenarios, in the source tree's layout (a scenario names its robot config
# as config/sim.yaml), e.g. /usr/share/ramp-sim/config/scenarios/hill30.yaml.
install(FILES sim.yaml cyclonedds-loopback.xml DESTINATION share/ramp-sim/config COMPONENT sim)
install(DIRECTORY scenarios DESTINATION share/ramp-sim/config COMPONENT sim)
