# Cross build for aarch64 robot computers (Jetson-class) from an x86-64 host:
# the whole robot binary (ramp with app/) and the tests, against a Debian 12
# arm64 sysroot made of Debian's own arm64 packages by scripts/sysroot.
# The compiler is clang targeting aarch64-linux-gnu, as natively (GCC 12 does
# not vectorise the planner's rollouts, on aarch64 either: 4-6x slower), with
# the sysroot's crt files, libgcc and libstdc++ (--gcc-toolchain into it) and
# lld. Everything the binary loads comes from that one sysroot, loader and
# libc included: a loader and a libc.so.6 of different origins hang in
# pthread_create.
#   cmake -S . -B build-arm64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchain/aarch64-linux-gnu.cmake
# The sysroot is RAMP_SYSROOT (cache variable or environment) where given,
# else what scripts/sysroot prints (it makes the sysroot when missing).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

if(NOT RAMP_SYSROOT AND DEFINED ENV{RAMP_SYSROOT})
  set(RAMP_SYSROOT "$ENV{RAMP_SYSROOT}")
endif()
if(NOT RAMP_SYSROOT)
  execute_process(COMMAND "${CMAKE_CURRENT_LIST_DIR}/../scripts/sysroot"
                  OUTPUT_VARIABLE RAMP_SYSROOT OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "scripts/sysroot failed (${rc}): no arm64 sysroot to build against")
  endif()
endif()
if(NOT EXISTS "${RAMP_SYSROOT}/usr/lib/aarch64-linux-gnu/libc.so")
  message(FATAL_ERROR "RAMP_SYSROOT=${RAMP_SYSROOT} is not an arm64 sysroot (scripts/sysroot makes one)")
endif()
set(RAMP_SYSROOT "${RAMP_SYSROOT}" CACHE PATH "Debian 12 arm64 sysroot (scripts/sysroot)")
# try_compile projects read this file again: they need the same sysroot.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES RAMP_SYSROOT)
set(CMAKE_SYSROOT "${RAMP_SYSROOT}")

find_program(RAMP_CROSS_CLANGXX NAMES clang++-14 clang++ REQUIRED)
find_program(RAMP_CROSS_CLANG NAMES clang-14 clang REQUIRED)
set(CMAKE_C_COMPILER ${RAMP_CROSS_CLANG})
set(CMAKE_CXX_COMPILER ${RAMP_CROSS_CLANGXX})
foreach(lang C CXX)
  set(CMAKE_${lang}_COMPILER_TARGET aarch64-linux-gnu)
  set(CMAKE_${lang}_COMPILER_EXTERNAL_TOOLCHAIN "${RAMP_SYSROOT}/usr")
endforeach()
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
foreach(kind EXE SHARED MODULE)
  set(CMAKE_${kind}_LINKER_FLAGS_INIT "-fuse-ld=lld")
endforeach()
# Jetson Orin / Xavier: ARMv8.2-A.
set(CMAKE_C_FLAGS_INIT "-march=armv8.2-a")
set(CMAKE_CXX_FLAGS_INIT "-march=armv8.2-a")

# Libraries, headers and CMake packages from the sysroot only; programs run at
# build time (Cyclone's idlc generating the DDS types) from the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# pkg-config (libpcap for hal) describes the sysroot's libraries.
set(ENV{PKG_CONFIG_LIBDIR}
    "${RAMP_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${RAMP_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${RAMP_SYSROOT}")
# Tests and the binary run under user-mode qemu with the sysroot as /
# (no binfmt needed).
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static;-L;${RAMP_SYSROOT})
