# Cross build for aarch64 robot computers (Jetson-class) from an x86-64 host.
# The compiler is clang targeting aarch64-linux-gnu, as natively (GCC 12 does
# not vectorise the planner's rollouts, on aarch64 either: 4-6x slower), with
# the C/C++ runtime of Debian's g++-aarch64-linux-gnu and arm64 multiarch
# -dev packages (dpkg --add-architecture arm64; scripts/setup installs them).
# Tests run under qemu-aarch64-static -L / (no binfmt needed). The prefix is /,
# where the arm64 multiarch libc6 lives, not /usr/aarch64-linux-gnu: mixing
# that loader with the multiarch libc.so.6 the tests also load (through
# libtbb/libgtest :arm64) hangs in pthread_create.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
find_program(RAMP_CROSS_CLANGXX NAMES clang++-14 clang++ REQUIRED)
find_program(RAMP_CROSS_CLANG NAMES clang-14 clang REQUIRED)
set(CMAKE_C_COMPILER ${RAMP_CROSS_CLANG})
set(CMAKE_CXX_COMPILER ${RAMP_CROSS_CLANGXX})
set(CMAKE_C_COMPILER_TARGET aarch64-linux-gnu)
set(CMAKE_CXX_COMPILER_TARGET aarch64-linux-gnu)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /usr/lib/aarch64-linux-gnu /usr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static;-L;/)
# Jetson Orin / Xavier: ARMv8.2-A.
set(CMAKE_CXX_FLAGS_INIT "-march=armv8.2-a")
# pkg-config (libpcap for hal) must describe the arm64 libraries, not the host's.
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")
