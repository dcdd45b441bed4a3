# The Cortex-M7 build's tests (preset cortex-m7): test images linked for QEMU's MPS2 AN500 and run
# by ctest under qemu-system-arm with semihosting (the toolchain's CROSSCOMPILING_EMULATOR).
# Each image is checked after linking: nm must find no allocator and no exception runtime in it,
# or the build fails (DESIGN.md section 5).
set(BBIP_CHECK_IMAGE ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_image_no_allocators.sh)

# bbip_add_mps2_image(<name> SOURCES <files...> [LIBS <libs...>] [NO_CHECK])
function(bbip_add_mps2_image name)
  cmake_parse_arguments(I "NO_CHECK" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${I_SOURCES} $<TARGET_OBJECTS:bbip_mps2_an500>)
  set_target_properties(${name} PROPERTIES SUFFIX .elf)
  target_link_libraries(${name} PRIVATE bbip_hal_semihosting bbip_warnings bbip_firmware_flags ${I_LIBS})
  target_link_options(${name} PRIVATE -T${BBIP_MPS2_AN500_LD} -Wl,-Map=$<TARGET_FILE:${name}>.map)
  set_target_properties(${name} PROPERTIES LINK_DEPENDS ${BBIP_MPS2_AN500_LD})
  if(NOT I_NO_CHECK)
    add_custom_command(TARGET ${name} POST_BUILD
      COMMAND ${BBIP_CHECK_IMAGE} ${CMAKE_NM} $<TARGET_FILE:${name}>
      COMMENT "nm: no allocator in ${name}" VERBATIM)
  endif()
endfunction()

# The golden replay: the demo compiled in as a table of floats, the hash compared in the image.
set(_demo ${PROJECT_SOURCE_DIR}/tests/golden/left_high_to_right_high_s01_d01.csv)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/golden_demo/golden_demo.hpp
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/demo_table.py ${_demo}
          ${CMAKE_CURRENT_BINARY_DIR}/golden_demo/golden_demo.hpp
  DEPENDS ${_demo} ${CMAKE_CURRENT_SOURCE_DIR}/tools/demo_table.py
  COMMENT "the golden demo as a table of floats" VERBATIM)
file(READ ${PROJECT_SOURCE_DIR}/tests/golden/golden_replay.hash _golden_hash)
string(STRIP "${_golden_hash}" _golden_hash)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/golden/golden_replay.hash)
bbip_add_mps2_image(golden_image SOURCES firmware/golden_image.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/golden_demo/golden_demo.hpp LIBS bbip_firmware_default)
target_include_directories(golden_image PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/golden_demo ${CMAKE_CURRENT_SOURCE_DIR}/firmware)
target_compile_definitions(golden_image PRIVATE BBIP_GOLDEN_HASH="${_golden_hash}")
add_test(NAME runtime.golden_hash COMMAND golden_image)
set_tests_properties(runtime.golden_hash PROPERTIES LABELS "runtime;timing" TIMEOUT 600)

# Its controls: a failing image fails, a fault ends the image with a failure (it does not hang),
# and an image with malloc in it is refused by the check (tests/firmware/image_controls.cpp).
set(BBIP_EXPECT_RUN ${CMAKE_CURRENT_SOURCE_DIR}/tools/expect_run.sh)
set(_controls failing fault malloc)
foreach(n RANGE 1 3)
  math(EXPR i "${n} - 1")
  list(GET _controls ${i} c)
  if(c STREQUAL "malloc")
    bbip_add_mps2_image(control_${c}_image SOURCES firmware/image_controls.cpp NO_CHECK)
  else()
    bbip_add_mps2_image(control_${c}_image SOURCES firmware/image_controls.cpp)
  endif()
  target_compile_definitions(control_${c}_image PRIVATE BBIP_CONTROL=${n} BBIP_CONTROL_NAME="${c}")
endforeach()
add_test(NAME cortex_m7.failing_image_fails
  COMMAND ${BBIP_EXPECT_RUN} --rc 1 --match "control image: failing"
          -- ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:control_failing_image>)
add_test(NAME cortex_m7.fault_ends_image
  COMMAND ${BBIP_EXPECT_RUN} --rc 1 --match "fault: the image stopped on a processor fault"
          -- ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:control_fault_image>)
add_test(NAME cortex_m7.image_check_finds_malloc
  COMMAND ${BBIP_EXPECT_RUN} --rc 1 --match "contains allocator" --match "malloc"
          -- ${BBIP_CHECK_IMAGE} ${CMAKE_NM} $<TARGET_FILE:control_malloc_image>)
set_tests_properties(cortex_m7.failing_image_fails cortex_m7.fault_ends_image
  cortex_m7.image_check_finds_malloc PROPERTIES LABELS "runtime;timing;honesty" TIMEOUT 60)

# Instructions per tick on the Cortex-M7: QEMU counts instructions (-icount shift=0) and SysTick
# times each tick of the golden demo (docs/performance.md).
bbip_add_mps2_image(tick_instructions_image SOURCES firmware/tick_instructions_image.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/golden_demo/golden_demo.hpp LIBS bbip_firmware_default)
target_include_directories(tick_instructions_image PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/golden_demo
  ${CMAKE_CURRENT_SOURCE_DIR}/firmware)
file(STRINGS ${PROJECT_SOURCE_DIR}/tests/golden/tick_instructions.txt _m7_base
     REGEX "^cortex-m7-update-max [0-9]+$")
string(REGEX REPLACE "^cortex-m7-update-max " "" _m7_base "${_m7_base}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/golden/tick_instructions.txt)
target_compile_definitions(tick_instructions_image PRIVATE BBIP_M7_TICK_BASELINE=${_m7_base}ull)
add_test(NAME timing.cortex_m7_tick_instructions
  COMMAND qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none
          -semihosting-config enable=on,target=native -icount shift=0
          -kernel $<TARGET_FILE:tick_instructions_image>)
set_tests_properties(timing.cortex_m7_tick_instructions PROPERTIES LABELS timing TIMEOUT 600)
# Its control: three ticks against a baseline of 1000 instructions fail, by name.
bbip_add_mps2_image(tick_instructions_control_image SOURCES firmware/tick_instructions_image.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/golden_demo/golden_demo.hpp LIBS bbip_firmware_default)
target_include_directories(tick_instructions_control_image PRIVATE
  ${CMAKE_CURRENT_BINARY_DIR}/golden_demo ${CMAKE_CURRENT_SOURCE_DIR}/firmware)
target_compile_definitions(tick_instructions_control_image PRIVATE BBIP_M7_TICK_BASELINE=1000ull
  BBIP_M7_TICKS=3)
add_test(NAME timing.cortex_m7_tick_instructions_control
  COMMAND ${BBIP_EXPECT_RUN} --rc 1 --match "FAIL, the most is more than 10 % above it"
          -- qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none
          -semihosting-config enable=on,target=native -icount shift=0
          -kernel $<TARGET_FILE:tick_instructions_control_image>)
set_tests_properties(timing.cortex_m7_tick_instructions_control PROPERTIES
  LABELS "timing;honesty" TIMEOUT 120)

# Size and stack: the golden image's sections, the blob in flash, the state in RAM, and the
# tick's deepest call path on the stack within its stated bound, 4 KiB (scripts/size_report.py).
string(REGEX REPLACE "nm$" "" _binutils "${CMAKE_NM}")
add_test(NAME firmware.size_and_stack
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/size_report.py --build ${CMAKE_BINARY_DIR}
          --image $<TARGET_FILE:golden_image> --tools ${_binutils} --stack-bound 4096)
set_tests_properties(firmware.size_and_stack PROPERTIES LABELS timing)
# Its control: a bound below the measured path fails, by name.
add_test(NAME firmware.size_and_stack_control
  COMMAND ${BBIP_EXPECT_RUN} --rc 1 --match "^FAIL: the tick's stack .* is above the bound 1,000 B"
          -- /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/size_report.py --build ${CMAKE_BINARY_DIR}
          --image $<TARGET_FILE:golden_image> --tools ${_binutils} --stack-bound 1000)
set_tests_properties(firmware.size_and_stack_control PROPERTIES LABELS "timing;honesty")
