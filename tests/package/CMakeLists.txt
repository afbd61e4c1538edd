# The Debian packages (cmake/packaging.cmake), installed into a clean Debian 12
# root: the package's dependencies resolve, ramp runs and checks its config,
# the installed unit verifies, lintian finds no error. Label package: the
# native stage runs it (scripts/test); it skips where debootstrap or chroot
# cannot run. The first run makes the cached root (minutes).
add_test(NAME package_install_debian12
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_in_debian12.sh ${CMAKE_BINARY_DIR})
set_tests_properties(package_install_debian12 PROPERTIES LABELS "package" SKIP_RETURN_CODE 77
                     TIMEOUT 1200 RUN_SERIAL TRUE)
