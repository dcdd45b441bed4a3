find_package(GTest REQUIRED)
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

# bbip_add_gtest(<name> LABELS <labels...> SOURCES <files...> [LIBS <libs...>])
function(bbip_add_gtest name)
  cmake_parse_arguments(T "" "" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE bbip_host bbip_warnings GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BBIP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

bbip_add_gtest(detmath_test LABELS kinematics SOURCES firmware/detmath_test.cpp)
bbip_add_gtest(kinematics_test LABELS kinematics SOURCES host/kinematics_test.cpp)
target_include_directories(kinematics_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(kinematics_test PRIVATE ${orocos_kdl_LIBRARIES})
bbip_add_gtest(dataset_test LABELS dataset SOURCES host/dataset_test.cpp)
bbip_add_gtest(synth_test LABELS synth SOURCES host/synth_test.cpp)

# The command line end to end: a small simulated dataset, read back through `bbip data`.
set(_cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_dataset)
add_test(NAME cli.synth_small
  COMMAND $<TARGET_FILE:bbip> synth --out ${_cli_out} --participants 2 --demos-per-class 2
          --switching-demos 2 --seed 7)
add_test(NAME cli.data_summary COMMAND $<TARGET_FILE:bbip> data --data ${_cli_out})
set_tests_properties(cli.data_summary PROPERTIES DEPENDS cli.synth_small
  PASS_REGULAR_EXPRESSION "left_high +4 demos.*switching/right_high_to_left_high +2 demos")
# A bad file: exit code 1 (not a crash) and the located message.
add_test(NAME cli.data_rejects_bad_dir
  COMMAND sh -c "out=$(\"$0\" data --data \"$1\" 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 1 ] && echo \"$out\" | grep -q \"bad.csv:3:2: column 'head_x': non-finite value 'nan'\""
          $<TARGET_FILE:bbip> ${CMAKE_CURRENT_SOURCE_DIR}/data/broken_dataset)
set_tests_properties(cli.synth_small cli.data_summary cli.data_rejects_bad_dir PROPERTIES LABELS "synth;dataset")

# The simulator's figure script (docs/dataset.md), on the small dataset.
find_program(BBIP_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(BBIP_SYSTEM_PYTHON)
  add_test(NAME plot.dataset_figure
    COMMAND ${BBIP_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/host_tools/scripts/plot_dataset.py
            --data ${_cli_out} --out ${CMAKE_CURRENT_BINARY_DIR}/dataset_small.png)
  set_tests_properties(plot.dataset_figure PROPERTIES DEPENDS cli.synth_small LABELS synth)
endif()

# Trainer and model blob (issue 3).
bbip_add_gtest(blob_test LABELS blob SOURCES host/blob_test.cpp)
bbip_add_gtest(train_test LABELS "train;blob" SOURCES host/train_test.cpp)

set(_model_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_model)
add_test(NAME cli.train_small
  COMMAND sh -c "mkdir -p \"$1\" && \"$0\" train --data \"$2\" --out \"$1/model.blob\""
          $<TARGET_FILE:bbip> ${_model_dir} ${_cli_out})
set_tests_properties(cli.train_small PROPERTIES DEPENDS cli.synth_small
  PASS_REGULAR_EXPRESSION "model [0-9a-f]+: 3 classes")
add_test(NAME cli.inspect_good COMMAND $<TARGET_FILE:bbip> inspect ${_model_dir}/model.blob)
set_tests_properties(cli.inspect_good PROPERTIES DEPENDS cli.train_small
  PASS_REGULAR_EXPRESSION "verification: ok")
# A corrupted copy: exit 1 and the status name.
add_test(NAME cli.inspect_corrupt
  COMMAND sh -c "cp \"$1/model.blob\" \"$1/bad.blob\" && printf '\\377' | dd of=\"$1/bad.blob\" bs=1 seek=4000 conv=notrunc 2>/dev/null; out=$(\"$0\" inspect \"$1/bad.blob\"); rc=$?; echo \"$out\"; [ $rc -eq 1 ] && echo \"$out\" | grep -q 'verification FAILED: section_crc_mismatch'"
          $<TARGET_FILE:bbip> ${_model_dir})
set_tests_properties(cli.inspect_corrupt PROPERTIES DEPENDS cli.train_small)
set_tests_properties(cli.train_small cli.inspect_good cli.inspect_corrupt PROPERTIES LABELS "blob;train")
