# The firmware runtime: header-only templates in include/bbip/fw/ (the controller tick, the filter
# and its parts, kinematics) and include/bbip/detmath.hpp (docs/architecture.md). Everything in
# firmware/ builds with bbip_firmware_flags (no exceptions, no RTTI) when compiled into an image.
add_library(bbip_firmware INTERFACE)
target_include_directories(bbip_firmware INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bbip_firmware INTERFACE Eigen3::Eigen ccd bbip_fp_policy bbip_blob_verify)

# The default firmware filter: the default model's filter compiled with the firmware flags.
if(TARGET bbip_model_hug_default)
  add_library(bbip_firmware_default STATIC src/default_filter.cpp)
  target_link_libraries(bbip_firmware_default
    PUBLIC bbip_firmware bbip_model_hug_default
    PRIVATE bbip_warnings bbip_firmware_flags)
endif()
