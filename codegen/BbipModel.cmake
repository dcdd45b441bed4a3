# bbip_add_model(<target> <blob> <name>)
#
# Builds a static library <target> holding the model <blob> as flash data; its generated header
# is included as "bbip/model/<name>/model_dims.hpp" (namespace bbip::model::<name>). Code
# generation runs at build time (the `bbip-codegen` tool, the same code as `bbip codegen`), so a
# firmware image for a model is built by naming its blob:
#   bbip_add_model(hug_default_model ${PROJECT_SOURCE_DIR}/codegen/models/hug_default.blob hug_default)
#   target_link_libraries(my_firmware PRIVATE hug_default_model)
#
# The generator is the bbip-codegen built here, or BBIP_CODEGEN (a build machine's, for a cross
# build): code generation always runs on the build machine.
function(bbip_add_model target blob name)
  set(root ${CMAKE_CURRENT_BINARY_DIR}/generated/${target})
  set(out ${root}/bbip/model/${name})
  if(BBIP_CODEGEN)
    set(generator ${BBIP_CODEGEN})
    set(generator_dependency ${BBIP_CODEGEN})
  else()
    set(generator $<TARGET_FILE:bbip-codegen>)
    set(generator_dependency bbip-codegen)  # a target: built before the generated sources
  endif()
  add_custom_command(
    OUTPUT ${out}/model_dims.hpp ${out}/model_data.cpp
    COMMAND ${generator} ${blob} --out ${out} --name ${name}
    DEPENDS ${generator_dependency} ${blob}
    COMMENT "bbip codegen ${name} <- ${blob}"
    VERBATIM)
  add_library(${target} STATIC ${out}/model_data.cpp ${out}/model_dims.hpp)
  target_include_directories(${target} PUBLIC ${root})
  target_link_libraries(${target} PUBLIC bbip_firmware)
endfunction()
