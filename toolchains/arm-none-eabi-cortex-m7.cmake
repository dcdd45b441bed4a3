# Cortex-M7 without an OS (e.g. an STM32H7): Debian's gcc-arm-none-eabi with newlib (nano), hard
# float on the double-precision FPU. Only the firmware core builds here (the blob verifier, the
# filter, the safety gate with libccd built from Debian's source package, the protocol), and the
# test images for QEMU's MPS2 AN500 board (hal/src/cortex_m/); ctest runs them under
# qemu-system-arm with semihosting (DESIGN.md section 5). Code generation runs the build
# machine's bbip-codegen (BBIP_CODEGEN).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m7)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
# No OS to link a try-compile program against.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(BBIP_TARGET_CPU_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
# Every function and object in its own section, so the image links only what it calls.
set(CMAKE_C_FLAGS_INIT "${BBIP_TARGET_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT
    "${BBIP_TARGET_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs -nostartfiles -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH /usr/lib/arm-none-eabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
# Eigen's CMake package lives in /usr/share (header-only, the same on every target).
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# A test image runs on QEMU's MPS2 AN500 (Cortex-M7) and reports through semihosting; its exit
# status is the program's. qemu-arm -cpu cortex-m7 aborts on this QEMU; the system emulator runs.
set(CMAKE_CROSSCOMPILING_EMULATOR
    qemu-system-arm;-M;mps2-an500;-nographic;-monitor;none;-serial;none;-semihosting-config;enable=on,target=native;-kernel)
