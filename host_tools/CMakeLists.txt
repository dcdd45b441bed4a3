find_package(CLI11 REQUIRED)

# The replay harness (docs/runtime.md): the firmware's controller tick in a capacity shape, so a
# model of any dimensions replays with no build at run time (src/replay.cpp), with what it reads
# and writes (demo CSVs, blobs: bbip_host_data). It needs no training library, so a build without
# the host tools (the aarch64 board's) has it too, as bbip-replay.
add_library(bbip_host_data STATIC src/dataset.cpp src/model.cpp)
target_include_directories(bbip_host_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bbip_host_data
  PUBLIC bbip_firmware bbip_blob_writer Eigen3::Eigen
  PRIVATE bbip_warnings)
add_library(bbip_replay STATIC src/replay.cpp src/filter_options.cpp src/replay_command.cpp)
target_link_libraries(bbip_replay
  PUBLIC bbip_host_data bbip_firmware CLI11::CLI11
  PRIVATE bbip_warnings)
add_executable(bbip-replay src/replay_main.cpp)
target_link_libraries(bbip-replay PRIVATE bbip_replay bbip_warnings CLI11::CLI11)

if(NOT BBIP_BUILD_HOST_TOOLS)
  return()
endif()

find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)

# Host library: config, URDF, simulator, training. Host code may use the standard library and
# exceptions freely; it calls the firmware's own code (kinematics, the filter).
add_library(bbip_host STATIC
  src/config.cpp
  src/outliers.cpp
  src/safety_model.cpp
  src/synth.cpp
  src/train.cpp
  src/urdf_model.cpp)
target_include_directories(bbip_host SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(bbip_host PRIVATE BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bbip_host
  PUBLIC bbip_host_data bbip_firmware bbip_blob_writer Eigen3::Eigen
  PRIVATE bbip_warnings yaml-cpp urdfdom::urdfdom_model)

# The evaluator (Table II: B-BIP, BIP, ProMP, LSTM) and the tuner, over the replay harness.
add_library(bbip_eval STATIC src/eval.cpp src/promp.cpp src/tune.cpp)
target_include_directories(bbip_eval PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bbip_eval
  PUBLIC bbip_replay bbip_host
  PRIVATE bbip_warnings)
target_compile_definitions(bbip_eval PRIVATE BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The bus tools (bbip drive-sim, bbip mocap-play): simulated CiA 402 drives and the mocap
# bridge on a SocketCAN interface, over the HAL and the board's protocol.
add_library(bbip_bus_tools STATIC src/bus_tools.cpp)
target_link_libraries(bbip_bus_tools
  PUBLIC bbip_board bbip_hal_linux_host
  PRIVATE bbip_host bbip_model_hug_default bbip_warnings)

add_executable(bbip src/main.cpp)
target_link_libraries(bbip PRIVATE bbip_host bbip_eval bbip_replay bbip_codegen bbip_bus_tools bbip_warnings
  CLI11::CLI11)
