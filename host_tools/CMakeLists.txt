find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)

# Host library: dataset I/O, config, URDF, simulator. Host code may use the standard library and
# exceptions freely; it calls the firmware's own code (kinematics, later the filter).
add_library(bbip_host STATIC
  src/config.cpp
  src/dataset.cpp
  src/geometry.cpp
  src/model.cpp
  src/synth.cpp
  src/train.cpp
  src/urdf_model.cpp)
target_include_directories(bbip_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(bbip_host SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(bbip_host PRIVATE BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bbip_host
  PUBLIC bbip_firmware bbip_blob_writer Eigen3::Eigen
  PRIVATE bbip_warnings yaml-cpp urdfdom::urdfdom_model)

# The replay harness: the firmware filter instantiated for every model compiled in, that is the
# two default models plus BBIP_EXTRA_MODELS (a list of blobs; `bbip eval` configures a build with
# its own models when their dimensions are not compiled in).
set(BBIP_EXTRA_MODELS "" CACHE STRING "extra model blobs to compile into the replay harness")
set(_extra_includes "")
set(_extra_tries "")
set(_extra_names "")
set(_extra_libs "")
set(_i 0)
foreach(_blob IN LISTS BBIP_EXTRA_MODELS)
  bbip_add_model(bbip_model_extra${_i} ${_blob} extra${_i})
  string(APPEND _extra_includes "#include \"bbip/model/extra${_i}/model_dims.hpp\"\n")
  string(APPEND _extra_tries "  if (try_engine<model::extra${_i}::Dims>(\"extra${_i}\", v, blob, config, out)) return true;\n")
  string(APPEND _extra_names "  out.push_back(describe<model::extra${_i}::Dims>(\"extra${_i}\"));\n")
  list(APPEND _extra_libs bbip_model_extra${_i})
  math(EXPR _i "${_i} + 1")
endforeach()
configure_file(src/extra_models.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/extra_models.cpp @ONLY)
add_library(bbip_replay STATIC src/replay.cpp src/eval.cpp src/promp.cpp src/filter_options.cpp
                               ${CMAKE_CURRENT_BINARY_DIR}/extra_models.cpp)
target_include_directories(bbip_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bbip_replay
  PUBLIC bbip_host bbip_firmware CLI11::CLI11
  PRIVATE bbip_warnings bbip_model_hug_default bbip_model_hug_default_bip ${_extra_libs})
target_compile_definitions(bbip_replay PRIVATE BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bbip src/main.cpp)
target_link_libraries(bbip PRIVATE bbip_host bbip_replay bbip_codegen bbip_warnings CLI11::CLI11)
