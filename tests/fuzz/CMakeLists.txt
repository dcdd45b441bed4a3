# libFuzzer targets (clang 14 with ASan + UBSan; the fuzz preset, docs/robustness.md). Each
# parser gets two tests with the labels robustness and fuzz:
#   fuzz.<target>_corpus  every committed input once (corpus/<target>: seeds and each crash found
#                         so far, kept as a regression)
#   fuzz.<target>         new inputs for BBIP_FUZZ_SECONDS from those seeds (run_fuzzer.sh); a
#                         crash fails the test and leaves the input in the build folder
# tests/fuzz/run_fuzzer.sh runs one longer by hand.
set(BBIP_FUZZ_SECONDS 20 CACHE STRING "seconds ctest fuzzes each target")
add_custom_target(bbip_fuzzers)
set(_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

function(bbip_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS;SOURCES;SEEDS" ${ARGN})
  add_executable(fuzz_${name} ${name}.cpp ${F_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS} bbip_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(bbip_fuzzers fuzz_${name})
  add_test(NAME fuzz.${name}_corpus COMMAND fuzz_${name} -runs=0 ${_corpus}/${name})
  add_test(NAME fuzz.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}>
            ${_corpus}/${name} ${CMAKE_CURRENT_BINARY_DIR}/work/${name} ${BBIP_FUZZ_SECONDS}
            ${F_SEEDS})
  set_tests_properties(fuzz.${name}_corpus fuzz.${name} PROPERTIES LABELS "robustness;fuzz")
  math(EXPR _timeout "${BBIP_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT ${_timeout})
endfunction()

bbip_fuzzer(blob_verify LIBS bbip_blob_verify
  SEEDS --blob ${PROJECT_SOURCE_DIR}/codegen/models/hug_default.blob)
bbip_fuzzer(can_frames LIBS bbip_board)
bbip_fuzzer(candump_line LIBS bbip_hal)
bbip_fuzzer(csv_read LIBS bbip_host_data)
# The config and URDF readers are compiled in (the host library they belong to holds the trainer,
# which the fuzz build has no use for).
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
set(_host ${PROJECT_SOURCE_DIR}/host_tools)
bbip_fuzzer(config_yaml SOURCES ${_host}/src/config.cpp LIBS bbip_host_data yaml-cpp
  SEEDS ${_host}/config/hug_default.yaml)
bbip_fuzzer(urdf_robot SOURCES ${_host}/src/urdf_model.cpp LIBS bbip_host_data urdfdom::urdfdom_model
  SEEDS ${_host}/robots/bbip_dual_arm/robot.urdf)
target_include_directories(fuzz_urdf_robot SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(fuzz_config_yaml PRIVATE BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(fuzz_urdf_robot PRIVATE BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# urdfdom's own leaks on malformed files (lsan_urdfdom.supp says why); bbip's are still found.
set_tests_properties(fuzz.urdf_robot_corpus fuzz.urdf_robot PROPERTIES
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_urdfdom.supp")
