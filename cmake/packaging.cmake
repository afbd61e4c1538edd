# Install rules of what is not a target or a config (docs, copyright,
# changelog, the maintainer scripts) and CPack's Debian packages, one a
# component:
#   ramp      ramp_<version>_<arch>.deb      the robot: ramp, its unit, configs, user, udev rule
#   sim       ramp-sim_<version>_<arch>.deb  the MuJoCo bench (it alone depends on MuJoCo)
# scripts/package builds them (amd64, then arm64 from the cross build). Library
# dependencies are computed by dpkg-shlibdeps; the version is project()'s.
include_guard(GLOBAL)
set(RAMP_DEB_DIR ${CMAKE_CURRENT_LIST_DIR}/deb)
set(RAMP_DOC_DIR share/doc/ramp)

# Docs of the ramp package: what the unit's Documentation= names, and the
# docs it links to, in the repository's layout so relative links hold.
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${RAMP_DOC_DIR} COMPONENT ramp)
file(GLOB RAMP_DOCS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${RAMP_DOCS} DESTINATION ${RAMP_DOC_DIR}/docs COMPONENT ramp)
# The Foxglove layout, for the operator's computer (Foxglove: Layouts, Import).
install(FILES ${PROJECT_SOURCE_DIR}/docs/foxglove/ramp.json ${PROJECT_SOURCE_DIR}/docs/foxglove/README.md
        DESTINATION ${RAMP_DOC_DIR}/docs/foxglove COMPONENT ramp)

# Every package carries its copyright file and a Debian changelog (gzip -9n,
# as dpkg expects), made from one source each.
set(CPACK_PACKAGE_CONTACT "ramp maintainers <maintainers@users.noreply.ramp.example>")
set(RAMP_DEB_CHANGELOG ${CMAKE_BINARY_DIR}/deb/changelog)
string(TIMESTAMP RAMP_DEB_DATE "%a, %d %b %Y 00:00:00 +0000" UTC)  # SOURCE_DATE_EPOCH where set
configure_file(${RAMP_DEB_DIR}/changelog.in ${RAMP_DEB_CHANGELOG} @ONLY)
find_program(RAMP_GZIP gzip REQUIRED)
add_custom_command(OUTPUT ${RAMP_DEB_CHANGELOG}.gz
                   COMMAND ${RAMP_GZIP} -9nkf ${RAMP_DEB_CHANGELOG} DEPENDS ${RAMP_DEB_CHANGELOG})
# Everything the packages hold that the build makes besides the binaries
# (scripts/package builds it with them). Not in the sanitizer builds' "all":
# the manual pages run the binaries, and nothing packages those builds.
set(RAMP_PACKAGE_FILES_ALL ALL)
if(RAMP_SANITIZE)
  set(RAMP_PACKAGE_FILES_ALL "")
endif()
add_custom_target(ramp_package_files ${RAMP_PACKAGE_FILES_ALL} DEPENDS ${RAMP_DEB_CHANGELOG}.gz)
set(CPACK_COMPONENTS_ALL ramp)
if(TARGET ramp-sim)
  list(APPEND CPACK_COMPONENTS_ALL sim)
endif()
foreach(component ${CPACK_COMPONENTS_ALL})
  set(package ramp)
  if(component STREQUAL "sim")
    set(package ramp-sim)
  endif()
  install(FILES ${RAMP_DEB_DIR}/copyright DESTINATION share/doc/${package} COMPONENT ${component})
  install(FILES ${RAMP_DEB_CHANGELOG}.gz DESTINATION share/doc/${package} RENAME changelog.gz
          COMPONENT ${component})
endforeach()

# One line on what each package is: its synopsis and its manual page's NAME.
set(RAMP_SUMMARY_ramp "onboard navigation for off-road robots (risk-aware mapping and planning)")
set(RAMP_SUMMARY_sim "MuJoCo test bench of the ramp navigation stack")

# Manual pages made from each binary's own --help (help2man), so they cannot
# drift from it; the cross build runs the binary under its emulator.
find_program(RAMP_HELP2MAN help2man)
function(ramp_manpage target component)
  if(NOT RAMP_HELP2MAN)
    message(STATUS "help2man not found (apt-get install help2man): no manual page for ${target}")
    return()
  endif()
  set(page ${CMAKE_BINARY_DIR}/man/${target}.1)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
  add_custom_command(OUTPUT ${page}.gz
                     COMMAND ${RAMP_HELP2MAN} -N --no-discard-stderr --version-string=${PROJECT_VERSION}
                             "--name=${RAMP_SUMMARY_${component}}" --output=${page}
                             "${emulator} $<TARGET_FILE:${target}>"
                     COMMAND ${RAMP_GZIP} -9nf ${page}
                     DEPENDS ${target} VERBATIM)
  add_custom_target(${target}_manpage DEPENDS ${page}.gz)
  add_dependencies(ramp_package_files ${target}_manpage)
  install(FILES ${page}.gz DESTINATION share/man/man1 COMPONENT ${component})
endfunction()
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/man)
ramp_manpage(ramp ramp)
if(TARGET ramp-sim)
  ramp_manpage(ramp-sim sim)
endif()

# ramp's maintainer script (the user, the udev rule) and its conffiles
# (config/CMakeLists.txt writes the list).
configure_file(${RAMP_DEB_DIR}/postinst ${CMAKE_BINARY_DIR}/deb/ramp/postinst COPYONLY)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ramp)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "ramp maintainers")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR}/packages)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
endif()

set(CPACK_DEBIAN_RAMP_PACKAGE_NAME ramp)
set(CPACK_DEBIAN_RAMP_FILE_NAME DEB-DEFAULT)
# systemd-sysusers makes the user at configure time (postinst); the libraries
# come from dpkg-shlibdeps.
set(CPACK_DEBIAN_RAMP_PACKAGE_DEPENDS systemd)
# `ramp recorder --plot` draws with matplotlib; the recorder itself needs nothing.
set(CPACK_DEBIAN_RAMP_PACKAGE_SUGGESTS "python3-matplotlib")
set(CPACK_DEBIAN_RAMP_PACKAGE_CONTROL_EXTRA
    ${CMAKE_BINARY_DIR}/deb/ramp/conffiles ${CMAKE_BINARY_DIR}/deb/ramp/postinst)
set(CPACK_COMPONENT_RAMP_DESCRIPTION
    "${RAMP_SUMMARY_ramp}
ramp reads LiDAR UDP packets, keeps a 2.5D terrain map in which only space with
ground support is known free, plans with a risk-aware MPPI planner and writes
wheel velocity commands to CiA 402 drives on CAN at 20 Hz, with odometry, goals
and telemetry over Cyclone DDS (ROS 2 compatible). It runs as the systemd
service ramp.service, configured in /etc/ramp.")

set(CPACK_DEBIAN_SIM_PACKAGE_NAME ramp-sim)
set(CPACK_DEBIAN_SIM_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_SIM_PACKAGE_SECTION science)
# ramp-sim hil runs the installed ramp next to it; the figures want matplotlib
# (without it ramp-sim says so and skips them).
set(CPACK_DEBIAN_SIM_PACKAGE_DEPENDS "ramp (= ${PROJECT_VERSION})")
set(CPACK_DEBIAN_SIM_PACKAGE_RECOMMENDS "python3, python3-matplotlib")
set(CPACK_COMPONENT_SIM_DESCRIPTION
    "${RAMP_SUMMARY_sim}
ramp-sim drives a simulated Warthog or Husky on a MuJoCo heightfield with
ramp's own pipeline, in lockstep or against the ramp binary in real time over
its real interfaces (hardware in the loop), and runs experiments of many
seeded trials. Not robot software: the ramp package never needs it.")

include(CPack)
