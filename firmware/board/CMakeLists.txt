# The board application (docs/board.md): the protocol's encoders and decoders (bbip_board, no
# OS) and, on Linux, the bbip-firmware program over SocketCAN.
add_library(bbip_board STATIC src/protocol.cpp)
target_include_directories(bbip_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bbip_board PUBLIC bbip_hal bbip_firmware PRIVATE bbip_warnings bbip_firmware_flags)

if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND TARGET bbip_firmware_default)
  add_executable(bbip-firmware src/main.cpp)
  target_link_libraries(bbip-firmware PRIVATE bbip_board bbip_firmware_default bbip_hal_linux
    bbip_warnings bbip_firmware_flags)
endif()
