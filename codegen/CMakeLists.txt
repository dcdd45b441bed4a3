# Code generation: blob -> model_dims.hpp + model_data.cpp (`bbip codegen`, and the build-time
# tool `bbip-codegen`), and bbip_add_model() that wires a model into a firmware target.
# The library goes with the host tools (`bbip codegen`) and with a code generator built here; a
# build given BBIP_CODEGEN (a cross build) runs that one (BbipModel.cmake).
if(BBIP_BUILD_HOST_TOOLS OR BBIP_BUILD_CODEGEN)
  add_library(bbip_codegen STATIC src/codegen.cpp)
  target_include_directories(bbip_codegen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(bbip_codegen PUBLIC bbip_blob_writer PRIVATE bbip_warnings)
endif()
if(BBIP_BUILD_CODEGEN)
  add_executable(bbip-codegen src/main.cpp)
  target_link_libraries(bbip-codegen PRIVATE bbip_codegen bbip_warnings)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/BbipModel.cmake)

# The default models (committed blobs; docs/runtime.md says how they were made):
#   hug_default      B-BIP, 3 classes, trained from `bbip synth` seed 1 with the default config
#   hug_default_bip  plain BIP (--single-class) from the same demos
bbip_add_model(bbip_model_hug_default ${CMAKE_CURRENT_SOURCE_DIR}/models/hug_default.blob hug_default)
bbip_add_model(bbip_model_hug_default_bip ${CMAKE_CURRENT_SOURCE_DIR}/models/hug_default_bip.blob hug_default_bip)
