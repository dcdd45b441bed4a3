# The hardware abstraction layer: the interfaces the board application runs against (CAN port,
# clock, watchdog, log, observation source) and their backends. No firmware logic here, and no
# Linux header outside src/linux/ and include/bbip/hal/linux/.
#   bbip_hal        the interfaces, the candump log format, the simulated clock (no OS)
#   bbip_hal_host   the replay backend (candump logs in and out) and the in-process bus (host code)
#   bbip_hal_linux  SocketCAN, CLOCK_MONOTONIC, /dev/watchdog, stderr (bbip_hal_linux_host: the
#                   same for host code)
add_library(bbip_hal STATIC src/can.cpp)
target_include_directories(bbip_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bbip_hal PRIVATE bbip_warnings bbip_firmware_flags)

# Host code (exceptions, files): not on a target without an OS.
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_library(bbip_hal_host STATIC src/replay_port.cpp)
  target_link_libraries(bbip_hal_host PUBLIC bbip_hal PRIVATE bbip_warnings)
endif()

# The Linux backends twice: with the firmware's flags for bbip-firmware, and with RTTI for the
# host tools (UBSan's vptr check needs the classes' type information where host code uses them).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(BBIP_HAL_LINUX_SOURCES src/linux/socketcan.cpp src/linux/linux_clock.cpp)
  add_library(bbip_hal_linux STATIC ${BBIP_HAL_LINUX_SOURCES})
  target_link_libraries(bbip_hal_linux PUBLIC bbip_hal PRIVATE bbip_warnings bbip_firmware_flags)
  add_library(bbip_hal_linux_host STATIC ${BBIP_HAL_LINUX_SOURCES})
  target_link_libraries(bbip_hal_linux_host PUBLIC bbip_hal PRIVATE bbip_warnings)
endif()

# Cortex-M without an OS: semihosting (the debug channel test images report through), and the
# start-up and linker script of QEMU's MPS2 AN500 board, on which the Cortex-M7 test images run.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_library(bbip_hal_semihosting STATIC src/cortex_m/semihosting.cpp)
  target_link_libraries(bbip_hal_semihosting PUBLIC bbip_hal PRIVATE bbip_warnings bbip_firmware_flags)
  add_library(bbip_mps2_an500 OBJECT src/cortex_m/mps2_an500/startup.cpp)
  target_link_libraries(bbip_mps2_an500 PUBLIC bbip_hal_semihosting PRIVATE bbip_warnings bbip_firmware_flags)
  set(BBIP_MPS2_AN500_LD ${CMAKE_CURRENT_SOURCE_DIR}/src/cortex_m/mps2_an500/mps2_an500.ld
      CACHE INTERNAL "the MPS2 AN500 test images' linker script")
endif()
