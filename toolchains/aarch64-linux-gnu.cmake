# The board: aarch64 Linux (e.g. a Cortex-A53 controller board). Debian's cross compiler
# (g++-aarch64-linux-gnu), arm64 libraries through multiarch (libccd-dev:arm64, libgtest-dev:arm64),
# and ctest runs the tests through qemu-aarch64 (qemu-user) with the arm64 sysroot (DESIGN.md
# section 5). Code generation runs the build machine's bbip-codegen (BBIP_CODEGEN).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /usr/lib/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
# Eigen's and GTest's CMake packages live in /usr/share and /usr/lib/aarch64-linux-gnu/cmake.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;/usr/aarch64-linux-gnu)
