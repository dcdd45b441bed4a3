find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)

# Host library: dataset I/O, config, URDF, simulator. Host code may use the standard library and
# exceptions freely; it calls the firmware's own code (kinematics, later the filter).
add_library(bbip_host STATIC
  src/config.cpp
  src/dataset.cpp
  src/model.cpp
  src/outliers.cpp
  src/safety_model.cpp
  src/synth.cpp
  src/train.cpp
  src/urdf_model.cpp)
target_include_directories(bbip_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(bbip_host SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(bbip_host PRIVATE BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bbip_host
  PUBLIC bbip_firmware bbip_blob_writer Eigen3::Eigen
  PRIVATE bbip_warnings yaml-cpp urdfdom::urdfdom_model)

# The replay harness and the evaluator: the firmware's controller tick in a capacity shape, so a
# model of any dimensions replays with no build at run time (host_tools/src/replay.cpp).
add_library(bbip_replay STATIC src/replay.cpp src/eval.cpp src/promp.cpp src/filter_options.cpp
  src/tune.cpp)
target_include_directories(bbip_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bbip_replay
  PUBLIC bbip_host bbip_firmware CLI11::CLI11
  PRIVATE bbip_warnings)
target_compile_definitions(bbip_replay PRIVATE BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The bus tools (bbip drive-sim, bbip mocap-play): simulated CiA 402 drives and the mocap
# bridge on a SocketCAN interface, over the HAL and the board's protocol.
add_library(bbip_bus_tools STATIC src/bus_tools.cpp)
target_link_libraries(bbip_bus_tools
  PUBLIC bbip_board bbip_hal_linux_host
  PRIVATE bbip_host bbip_model_hug_default bbip_warnings)

add_executable(bbip src/main.cpp)
target_link_libraries(bbip PRIVATE bbip_host bbip_replay bbip_codegen bbip_bus_tools bbip_warnings
  CLI11::CLI11)
