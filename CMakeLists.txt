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
option(BBIP_BUILD_TESTS "Build the tests" ON)
option(BBIP_SANITIZE "This build is instrumented with sanitizers (set by the asan preset)" OFF)
option(BBIP_DETERMINISTIC "Bit-exact floating point across targets (no FMA contraction, no Eigen SIMD)" ON)

include(cmake/BbipCompileOptions.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(model_blob)
add_subdirectory(codegen)
add_subdirectory(firmware)
if(BBIP_BUILD_HOST_TOOLS)
  add_subdirectory(host_tools)
endif()
if(BBIP_BUILD_TESTS AND BBIP_BUILD_HOST_TOOLS)
  enable_testing()
  add_subdirectory(tests)
endif()
