cmake_minimum_required(VERSION 3.25)
project(bbip VERSION 0.1.0 LANGUAGES CXX)

# bbip: Blending Bayesian Interaction Primitives as fixed-size inference firmware.
# One build for firmware, host tools and tests; see CMakePresets.json for the presets.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(BBIP_BUILD_HOST_TOOLS "Build the bbip host command" ON)
# The replay harness alone (bbip-replay) needs no training library: on by default wherever there
# is an OS (the aarch64 board's build has it without the host tools).
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(_bbip_replay_default OFF)
else()
  set(_bbip_replay_default ON)
endif()
option(BBIP_BUILD_REPLAY "Build the replay harness (bbip-replay)" ${_bbip_replay_default})
option(BBIP_BUILD_TESTS "Build the tests" ON)
option(BBIP_SANITIZE "This build is instrumented with sanitizers (set by the asan preset)" OFF)
option(BBIP_FUZZ "Build the libFuzzer targets, tests/fuzz (clang; the fuzz preset)" OFF)
option(BBIP_DETERMINISTIC "Bit-exact floating point across targets (no FMA contraction, no Eigen SIMD)" ON)
# Code generation runs on the build machine. A native build makes its own bbip-codegen; a cross
# build (or any build given one) runs this host-built one instead.
set(BBIP_CODEGEN "" CACHE FILEPATH "bbip-codegen built for the build machine (required when cross-compiling)")
if(CMAKE_CROSSCOMPILING AND NOT BBIP_CODEGEN)
  message(FATAL_ERROR "cross-compiling needs a host-built code generator: configure with "
                      "-DBBIP_CODEGEN=<build machine's build>/bin/bbip-codegen")
endif()
if(BBIP_CODEGEN)
  set(BBIP_BUILD_CODEGEN OFF)
else()
  set(BBIP_BUILD_CODEGEN ON)
endif()

include(cmake/BbipCompileOptions.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# libccd (Debian libccd-dev, double precision): the safety gate's capsule checks (GJK). A target
# without an OS (Cortex-M7) builds it from Debian's source package instead.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  enable_language(C)
  include(cmake/BbipCcdFromSource.cmake)
else()
  find_package(ccd 2.0 REQUIRED CONFIG)
endif()

add_subdirectory(model_blob)
add_subdirectory(codegen)
add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(firmware/board)
if(BBIP_BUILD_HOST_TOOLS OR BBIP_BUILD_REPLAY)
  add_subdirectory(host_tools)
endif()
# Without the host tools, the tests that need none: the firmware's own (tests/CMakeLists.txt).
if(BBIP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BBIP_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
