# The model blob: format header (shared), verifier and views (firmware side, no heap, no
# exceptions), writer (host).
add_library(bbip_blob_verify STATIC src/verify.cpp)
target_include_directories(bbip_blob_verify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The firmware's Cholesky (header-only, bbip/fw/gaussian.hpp): the verifier is firmware code.
target_include_directories(bbip_blob_verify PRIVATE ${PROJECT_SOURCE_DIR}/firmware/include)
target_link_libraries(bbip_blob_verify PRIVATE bbip_warnings bbip_firmware_flags bbip_fp_policy)

# The writer and the host's file output (bbip/blob/file_output.hpp): host tools, the replay
# harness, and the build machine's code generator.
if(BBIP_BUILD_HOST_TOOLS OR BBIP_BUILD_CODEGEN OR BBIP_BUILD_REPLAY)
  add_library(bbip_blob_writer STATIC src/writer.cpp src/file_output.cpp)
  target_link_libraries(bbip_blob_writer PUBLIC bbip_blob_verify PRIVATE bbip_warnings)
endif()
