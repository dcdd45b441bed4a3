# A target without an OS (Cortex-M7): test images under qemu-system-arm instead (cortex_m7.cmake).
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  include(${CMAKE_CURRENT_SOURCE_DIR}/cortex_m7.cmake)
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# bbip_gtest_tests(<gtest binary> LABELS <labels...>): its tests as ctests. In the plain presets
# each test is one ctest (gtest_discover_tests), its skips counted one by one (check_skips.py).
# Under the sanitizers each binary is one ctest, its tests in one process: they then share the
# binary's one-time setups (a simulated dataset, a trained model), which dominate a sanitized
# run, and the preset's GTEST_FILTER leaves out what it cannot afford.
# LOCK: a ctest resource lock its tests hold (bus_timing for tests that use both cores, below).
function(bbip_gtest_tests target)
  cmake_parse_arguments(T "" "LOCK" "LABELS" ${ARGN})
  if(BBIP_SANITIZE)
    add_test(NAME ${target} COMMAND ${target})
    set_tests_properties(${target} PROPERTIES LABELS "${T_LABELS}")
    if(T_LOCK)
      set_tests_properties(${target} PROPERTIES RESOURCE_LOCK ${T_LOCK})
    endif()
    return()
  endif()
  set(_lock "")
  if(T_LOCK)
    set(_lock " RESOURCE_LOCK ${T_LOCK}")  # text in the include file below
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
  # The labels are set on the discovered tests by a file ctest reads after them:
  # gtest_discover_tests' PROPERTIES would split a list of several labels.
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake"
    "if(${target}_TESTS)\n  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${T_LABELS}\"${_lock})\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
    "${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake")
endfunction()

# Tests that read another test's output name it as a ctest fixture (FIXTURES_SETUP /
# FIXTURES_REQUIRED), never by DEPENDS alone: `ctest -L <label>` and `ctest -R <name>` then run
# the setup first in a fresh build folder, and every setup removes its old output before writing
# (test honesty.test_properties checks both). Command-line checks go through
# tools/expect_run.sh, which checks the exit code and the output together.
set(BBIP_EXPECT_RUN ${CMAKE_CURRENT_SOURCE_DIR}/tools/expect_run.sh)
# The command-line tests' scripts (each says what it checks and takes its paths as arguments).
set(BBIP_CLI ${CMAKE_CURRENT_SOURCE_DIR}/cli)

# The firmware's own tests, which need no host tools: they run in a firmware-only build too
# (-DBBIP_BUILD_HOST_TOOLS=OFF, test architecture.firmware_only_build).
add_executable(detmath_test firmware/detmath_test.cpp)
target_link_libraries(detmath_test PRIVATE bbip_firmware bbip_warnings GTest::gtest_main)
bbip_gtest_tests(detmath_test LABELS kinematics)
# The no-heap proof replaces malloc and operator new; sanitizers bring their own allocator, so it
# runs in the plain presets (release, debug), which is what ships.
if(NOT BBIP_SANITIZE)
  add_executable(alloc_test firmware/alloc_test.cpp firmware/counting_allocator.cpp)
  target_link_libraries(alloc_test PRIVATE bbip_firmware bbip_model_hug_default bbip_warnings GTest::gtest_main ${CMAKE_DL_LIBS})
  # operator delete frees what our operator new took from the real malloc: not a mismatch.
  target_compile_options(alloc_test PRIVATE -Wno-mismatched-new-delete)
  set_source_files_properties(firmware/counting_allocator.cpp PROPERTIES
    COMPILE_OPTIONS -Wno-mismatched-new-delete)
  bbip_gtest_tests(alloc_test LABELS runtime)
endif()

# Issue 22: the HAL's portable backends (the candump format, the replay port, the in-process bus).
add_executable(hal_test firmware/hal_test.cpp)
target_link_libraries(hal_test PRIVATE bbip_hal_host bbip_warnings GTest::gtest_main)
bbip_gtest_tests(hal_test LABELS can)

# The golden replay's hash, the same on every target (x86-64 here, aarch64 under qemu): the
# firmware's output is bit-identical across them (DESIGN.md section 5).
add_executable(golden_hash firmware/golden_hash.cpp)
target_link_libraries(golden_hash PRIVATE bbip_firmware_default bbip_warnings)
add_test(NAME runtime.golden_hash
  COMMAND golden_hash ${PROJECT_SOURCE_DIR}/tests/golden/left_high_to_right_high_s01_d01.csv
          ${PROJECT_SOURCE_DIR}/tests/golden/golden_replay.hash)
set_tests_properties(runtime.golden_hash PROPERTIES LABELS "runtime;timing")
# The same replay with the firmware built for the host's widest SIMD (-march=native: 64-byte
# vectors with AVX-512, bbip/fw/lanes.hpp) and for AVX2 (x86-64-v3: 32-byte vectors, skipped on a
# CPU without AVX2): wider vectors, the same operations, the same hash.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT BBIP_SANITIZE)
  set(_widths wide avx2)
  set(_marches native x86-64-v3)
  foreach(width march IN ZIP_LISTS _widths _marches)
    add_library(bbip_firmware_default_${width} STATIC
      ${PROJECT_SOURCE_DIR}/firmware/src/default_filter.cpp)
    target_link_libraries(bbip_firmware_default_${width} PUBLIC bbip_firmware
      bbip_model_hug_default PRIVATE bbip_warnings bbip_firmware_flags)
    add_executable(golden_hash_${width} firmware/golden_hash.cpp)
    target_link_libraries(golden_hash_${width} PRIVATE bbip_firmware_default_${width}
      bbip_warnings)
    foreach(t bbip_firmware_default_${width} golden_hash_${width})
      target_compile_options(${t} PRIVATE -march=${march})
    endforeach()
  endforeach()
  add_test(NAME runtime.golden_hash_wide_simd
    COMMAND golden_hash_wide ${PROJECT_SOURCE_DIR}/tests/golden/left_high_to_right_high_s01_d01.csv
            ${PROJECT_SOURCE_DIR}/tests/golden/golden_replay.hash)
  add_test(NAME runtime.golden_hash_avx2
    COMMAND sh -c "grep -qw avx2 /proc/cpuinfo || exit 77; exec \"$@\"" golden_hash_avx2
            $<TARGET_FILE:golden_hash_avx2>
            ${PROJECT_SOURCE_DIR}/tests/golden/left_high_to_right_high_s01_d01.csv
            ${PROJECT_SOURCE_DIR}/tests/golden/golden_replay.hash)
  set_tests_properties(runtime.golden_hash_wide_simd runtime.golden_hash_avx2 PROPERTIES
    LABELS "runtime;timing")
  set_tests_properties(runtime.golden_hash_avx2 PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The firmware library must not reference any allocator: nm over the default firmware filter,
# the verifier and the model data (DESIGN.md section 5).
add_test(NAME firmware.no_allocator_symbols
  COMMAND ${BBIP_CLI}/no_allocator_symbols.sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_no_allocators.sh
          $<TARGET_FILE:bbip_firmware_default> $<TARGET_FILE:bbip_blob_verify>
          $<TARGET_FILE:bbip_model_hug_default>)
set_tests_properties(firmware.no_allocator_symbols PROPERTIES LABELS runtime)
# Its positive control: a library that calls every allocator is refused, each one named.
add_library(bbip_allocating_control STATIC tools/allocating.cpp)
target_link_libraries(bbip_allocating_control PRIVATE bbip_warnings)
add_test(NAME firmware.no_allocator_symbols_control
  COMMAND ${BBIP_EXPECT_RUN} --rc 1 --match " U malloc" --match " U calloc" --match " U realloc"
          --match " U free" --match " U aligned_alloc" --match " U posix_memalign"
          --match " U memalign" --match " U valloc" --match " U pvalloc"
          --match " U operator new\\(unsigned long\\)$"
          --match " U operator new\\(unsigned long, std::align_val_t\\)"
          --match " U __cxa_throw" --match " U __cxa_allocate_exception"
          -- ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_no_allocators.sh
          $<TARGET_FILE:bbip_allocating_control>)
set_tests_properties(firmware.no_allocator_symbols_control PROPERTIES LABELS "runtime;honesty")

# Size and stack of the board program (the aarch64 preset writes GCC's call graph): the tick's
# deepest call path within its stated bound, 4 KiB (scripts/size_report.py).
if(BBIP_STACK_REPORT AND TARGET bbip-firmware)
  string(REGEX REPLACE "nm$" "" _binutils "${CMAKE_NM}")
  add_test(NAME firmware.size_and_stack
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/size_report.py --build ${CMAKE_BINARY_DIR}
            --image $<TARGET_FILE:bbip-firmware> --tools ${_binutils} --stack-bound 4096)
  set_tests_properties(firmware.size_and_stack PROPERTIES LABELS timing)
endif()

# The replay harness on its own (bbip-replay, what the aarch64 board's build has): the golden
# replay to the last bit, under qemu-aarch64 in that preset.
if(TARGET bbip-replay)
  set(_golden ${PROJECT_SOURCE_DIR}/tests/golden/left_high_to_right_high_s01_d01)
  add_test(NAME golden.replay_harness
    COMMAND ${BBIP_CLI}/golden_replay.sh $<TARGET_FILE:bbip-replay>
            ${PROJECT_SOURCE_DIR}/codegen/models/hug_default.blob ${_golden} default
            ${CMAKE_CURRENT_BINARY_DIR}/golden_replay_harness.csv)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _runner)
  set_tests_properties(golden.replay_harness PROPERTIES LABELS "runtime;timing"
    ENVIRONMENT "BBIP_RUNNER=${_runner}")
endif()

if(NOT BBIP_BUILD_HOST_TOOLS)
  return()
endif()

find_package(orocos_kdl REQUIRED)

# bbip_add_gtest(<name> LABELS <labels...> SOURCES <files...> [LIBS <libs...>] [LOCK <lock>])
function(bbip_add_gtest name)
  cmake_parse_arguments(T "" "LOCK" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE bbip_host bbip_warnings GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BBIP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  bbip_gtest_tests(${name} LABELS ${T_LABELS} LOCK ${T_LOCK})
endfunction()

bbip_add_gtest(kinematics_test LABELS kinematics SOURCES firmware/kinematics_test.cpp)
# Issue 21 (the safety gate): the capsule checks, libccd against the closed form.
# FCL (test-only) is the second oracle of the capsule checks.
find_package(fcl REQUIRED CONFIG)
bbip_add_gtest(collision_test LABELS safety SOURCES firmware/collision_test.cpp LIBS fcl)
# The gate itself on the default model's safety model (the demonstrated hugs, the limits, a
# prediction in the torso or the head, the verifier).
bbip_add_gtest(safety_gate_test LABELS safety SOURCES firmware/safety_gate_test.cpp
  LIBS bbip_replay bbip_model_hug_default)
# Issue 25: the soak, hug after hug as the board runs them: finite, no allocation (the counting
# allocator, so not under sanitizers), the same bits every pass, constant work.
if(NOT BBIP_SANITIZE)
  bbip_add_gtest(soak_test LABELS robustness
    SOURCES firmware/soak_test.cpp firmware/counting_allocator.cpp
    LIBS bbip_model_hug_default ${CMAKE_DL_LIBS})
endif()
# Issue 25: faults in the observations of whole hugs, through the controller tick. In the plain
# presets: a tick under the sanitizers costs about 30 times as much (the golden demo alone took
# 50 s of the asan preset's ctest), and the sanitizers see the input check's paths in filter_test
# and the board's in board_faults_test.
if(NOT BBIP_SANITIZE)
  bbip_add_gtest(fault_injection_test LABELS robustness SOURCES firmware/fault_injection_test.cpp
    LIBS bbip_model_hug_default)
endif()
target_include_directories(kinematics_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(kinematics_test PRIVATE ${orocos_kdl_LIBRARIES})
# Issue 22 (the board application): the state machine on an in-process bus with the drive
# simulator's drives; the real kernel's SocketCAN in tests/can/ below.
bbip_add_gtest(board_test LABELS can SOURCES firmware/board_test.cpp
  LIBS bbip_board bbip_bus_tools bbip_replay bbip_firmware_default bbip_hal_host)
# Issue 25: faults in the mocap stream through the board (dropouts, order, spoofed numbers).
bbip_add_gtest(board_faults_test LABELS can robustness SOURCES firmware/board_faults_test.cpp
  LIBS bbip_board bbip_bus_tools bbip_replay bbip_firmware_default bbip_hal_host)
# Issue 23: its schedule on the simulated clock (overruns, missed deadlines, the 120 Hz grid).
bbip_add_gtest(timing_test LABELS timing SOURCES firmware/timing_test.cpp
  LIBS bbip_board bbip_bus_tools bbip_firmware_default bbip_hal_host)
bbip_add_gtest(dataset_test LABELS dataset SOURCES host_tools/dataset_test.cpp)

# Issue 22 on a real kernel: each bus scenario boots user-mode Linux with SocketCAN and vcan
# (tests/can/uml.sh; DESIGN.md section 5) and runs the drive simulator, the board application
# and the mocap player with candump capturing the bus, then check_bus.py decodes the log with
# the DBC. They time the bus at 120 Hz: each holds the resource lock bus_timing, as does every
# test that uses both cores, so a guest shares this 2-core machine with at most one
# single-threaded test (beside a busy loop on the other core, the hug and flood scenarios overran
# no tick). In the plain presets only (ASan's shadow memory does not map inside the 512 MiB
# guest). A run on a starved machine is repeated (run_scenario.sh, at most three runs of about a
# minute each): hence the timeout.
# The DBC against the protocol's encoders: one frame of each kind, decoded with canmatrix.
add_executable(protocol_frames firmware/protocol_frames.cpp)
target_link_libraries(protocol_frames PRIVATE bbip_board bbip_warnings)
add_test(NAME can.dbc_frames
  COMMAND sh -c "$<TARGET_FILE:protocol_frames> > protocol_frames.txt && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/can/check_bus.py dbc protocol_frames.txt --dbc ${PROJECT_SOURCE_DIR}/firmware/board/bbip.dbc"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(can.dbc_frames PROPERTIES LABELS can)
if(NOT BBIP_SANITIZE)
  foreach(scenario hug estop mocap_loss heartbeat back_pressure bus_off watchdog spoof flood
          drive_reboot bus_down)
    add_test(NAME can.bus_${scenario}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/can/run_scenario.sh ${scenario}
              ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/can/${scenario})
    set_tests_properties(can.bus_${scenario} PROPERTIES LABELS can RESOURCE_LOCK bus_timing
      TIMEOUT 600)
  endforeach()
  # Issue 25's faults on the kernel: a spoofed mocap sender, a flood of foreign frames, drives
  # rebooting mid-hug, the interface down and up again.
  set_tests_properties(can.bus_spoof can.bus_flood can.bus_drive_reboot can.bus_bus_down
    PROPERTIES LABELS "can;robustness")
endif()

# Issue 20 (the learning core on other data): one set of defaults, the config's form and units.
bbip_add_gtest(config_test LABELS data SOURCES host_tools/config_test.cpp)
bbip_add_gtest(synth_test LABELS synth SOURCES host_tools/synth_test.cpp)

# The command line end to end: a small simulated dataset, read back through `bbip data`.
set(_cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_dataset)
add_test(NAME cli.synth_small COMMAND ${BBIP_CLI}/synth_small.sh $<TARGET_FILE:bbip> ${_cli_out})
set_tests_properties(cli.synth_small PROPERTIES FIXTURES_SETUP small_dataset)
add_test(NAME cli.data_summary
  COMMAND ${BBIP_EXPECT_RUN} --match "left_high +4 demos"
          --match "switching/right_high_to_left_high +2 demos" -- $<TARGET_FILE:bbip> data --data ${_cli_out})
set_tests_properties(cli.data_summary PROPERTIES FIXTURES_REQUIRED small_dataset)
# An output folder with something in it is refused, and --overwrite replaces an earlier dataset
# (a stale demo left there is gone) but not a folder with other files in it.
add_test(NAME cli.synth_output_folder
  COMMAND ${BBIP_CLI}/synth_output_folder.sh $<TARGET_FILE:bbip> ${BBIP_EXPECT_RUN} ${CMAKE_CURRENT_BINARY_DIR})
# A bad file: exit code 1 (not a crash) and the located message.
add_test(NAME cli.data_rejects_bad_dir
  COMMAND ${BBIP_EXPECT_RUN} --rc 1 --match "bad.csv:3:2: column 'head_x': non-finite value 'nan'"
          -- $<TARGET_FILE:bbip> data --data ${CMAKE_CURRENT_SOURCE_DIR}/data/broken_dataset)
set_tests_properties(cli.synth_small cli.data_summary cli.data_rejects_bad_dir cli.synth_output_folder
  PROPERTIES LABELS "synth;dataset")

# The simulator's figure script (docs/dataset.md), on the small dataset.
find_program(BBIP_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(BBIP_SYSTEM_PYTHON)
  add_test(NAME plot.dataset_figure
    COMMAND ${BBIP_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/host_tools/scripts/plot_dataset.py
            --data ${_cli_out} --out ${CMAKE_CURRENT_BINARY_DIR}/dataset_small.png)
  set_tests_properties(plot.dataset_figure PROPERTIES FIXTURES_REQUIRED small_dataset LABELS synth)
  # The separability check with history (docs/tuning.md, "Where the non-switching error goes"):
  # both tables (accuracy, probability of the true class) with all ten tenths and six columns,
  # and late in the hug (last tenth) one frame's LDA tells the class on held-out people.
  add_test(NAME plot.separability_history
    COMMAND ${BBIP_CLI}/separability_history.sh ${BBIP_SYSTEM_PYTHON}
            ${PROJECT_SOURCE_DIR}/host_tools/scripts/plot_dataset.py ${_cli_out}
            ${CMAKE_CURRENT_BINARY_DIR}/dataset_small_sep.png)
  set_tests_properties(plot.separability_history PROPERTIES FIXTURES_REQUIRED small_dataset
    LABELS synth)
endif()

# Trainer and model blob (issue 3).
bbip_add_gtest(blob_test LABELS blob SOURCES model_blob/blob_test.cpp)
# Issue 25: the host's file output when a write fails or its writer is killed.
bbip_add_gtest(file_output_test LABELS blob robustness SOURCES model_blob/file_output_test.cpp)
bbip_add_gtest(train_test LABELS "train;blob" SOURCES host_tools/train_test.cpp)

set(_model_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_model)
add_test(NAME cli.train_small
  COMMAND ${BBIP_CLI}/train_small.sh $<TARGET_FILE:bbip> ${BBIP_EXPECT_RUN} ${_cli_out} ${_model_dir})
set_tests_properties(cli.train_small PROPERTIES FIXTURES_REQUIRED small_dataset
  FIXTURES_SETUP small_model)
add_test(NAME cli.inspect_good
  COMMAND ${BBIP_EXPECT_RUN} --match "verification: ok"
          -- $<TARGET_FILE:bbip> inspect ${_model_dir}/model.blob)
set_tests_properties(cli.inspect_good PROPERTIES FIXTURES_REQUIRED small_model)
# A corrupted copy: exit 1 and the status name.
# One byte in the middle of the blob, inside the ensembles (the bulk of it), not in padding.
add_test(NAME cli.inspect_corrupt
  COMMAND ${BBIP_CLI}/inspect_corrupt.sh $<TARGET_FILE:bbip> ${BBIP_EXPECT_RUN} ${_model_dir})
set_tests_properties(cli.inspect_corrupt PROPERTIES FIXTURES_REQUIRED small_model)
set_tests_properties(cli.train_small cli.inspect_good cli.inspect_corrupt PROPERTIES LABELS "blob;train")
# The issue-19 example: a model trained on one's own demos replays, with no compiler on PATH.
add_test(NAME architecture.replay_new_dimensions
  COMMAND ${BBIP_CLI}/replay_new_dimensions.sh $<TARGET_FILE:bbip> ${BBIP_EXPECT_RUN}
          ${_model_dir}/model.blob ${_cli_out}/switching ${CMAKE_CURRENT_BINARY_DIR}/replay_new_dims)
set_tests_properties(architecture.replay_new_dimensions PROPERTIES LABELS architecture
  FIXTURES_REQUIRED "small_dataset;small_model")

# Runtime, codegen and replay (issue 4).
bbip_add_gtest(filter_test LABELS runtime SOURCES firmware/filter_test.cpp LIBS bbip_model_hug_default bbip_model_hug_default_bip)

# Benchmarks (built, not run by ctest: speed targets belong in benchmarks you rerun).
find_package(benchmark REQUIRED)
add_library(bbip_bench_paper_blob STATIC bench/paper_blob.cpp)
target_link_libraries(bbip_bench_paper_blob PUBLIC bbip_host bbip_model_hug_default PRIVATE bbip_warnings)
add_executable(tick_benchmark bench/tick_benchmark.cpp)
target_link_libraries(tick_benchmark PRIVATE bbip_bench_paper_blob bbip_warnings benchmark::benchmark)
target_compile_definitions(tick_benchmark PRIVATE BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Issue 23: constant work per tick. Single ticks' instructions under callgrind (the golden demo
# and a held-out person's middle hug, each clean, with a dropout, a NaN, an implausible jump and
# the head close), each path's spread without the safety gate within 1 %, and the medians and
# the gate's most within 10 % of the committed baseline (docs/performance.md).
# The instruction counters and the vectorised benchmark are for the plain presets only: the
# sanitizers change the counts, and nothing runs them there.
if(NOT BBIP_SANITIZE)
  # The flash image's tick once per demo frame, for callgrind's instruction count (doc_numbers.py).
  add_executable(tick_count bench/tick_count.cpp)
  target_link_libraries(tick_count PRIVATE bbip_host bbip_model_hug_default bbip_warnings)
  # Single ticks' instructions across demos and what a tick meets (tests/tools/tick_cost.py).
  add_executable(tick_cost bench/tick_cost.cpp)
  target_link_libraries(tick_cost PRIVATE bbip_host_data bbip_firmware_default bbip_warnings)
  add_test(NAME timing.tick_instructions
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/tick_cost.py
            --tick-cost $<TARGET_FILE:tick_cost> --work ${CMAKE_CURRENT_BINARY_DIR}/tick_cost
            --synth $<TARGET_FILE:bbip> --synth-only middle
            --baseline ${PROJECT_SOURCE_DIR}/tests/golden/tick_instructions.txt
            ${PROJECT_SOURCE_DIR}/tests/golden/left_high_to_right_high_s01_d01.csv)
  set_tests_properties(timing.tick_instructions PROPERTIES LABELS timing TIMEOUT 900
    FIXTURES_SETUP tick_cost)
  add_test(NAME timing.tick_instructions_control
    COMMAND ${BBIP_CLI}/tick_cost_control.sh ${BBIP_EXPECT_RUN}
            ${CMAKE_CURRENT_SOURCE_DIR}/tools/tick_cost.py ${CMAKE_CURRENT_BINARY_DIR}/tick_cost
            ${PROJECT_SOURCE_DIR}/tests/golden/tick_instructions.txt)
  set_tests_properties(timing.tick_instructions_control PROPERTIES LABELS "timing;honesty"
    FIXTURES_REQUIRED tick_cost)
  # The same benchmark for the host's widest SIMD, bit-exact (the policy's flags still apply:
  # the vectors are wider, the operations the same), and with fast math for real: the flags are
  # the source file's own (tick_benchmark_fast.cpp includes tick_benchmark.cpp), which come after
  # the policy's on the command line. tick_benchmark_avx2 is bit-exact at AVX2's width
  # (x86-64-v3), the widest that valgrind 3.19 runs: callgrind counts its instructions where the
  # CPU's counters are not available. tests/bench/side_by_side.sh runs all four.
  add_executable(tick_benchmark_wide bench/tick_benchmark.cpp)
  add_executable(tick_benchmark_avx2 bench/tick_benchmark.cpp)
  add_executable(tick_benchmark_fast bench/tick_benchmark_fast.cpp)
  foreach(t tick_benchmark_wide tick_benchmark_avx2 tick_benchmark_fast)
    target_link_libraries(${t} PRIVATE bbip_bench_paper_blob bbip_warnings benchmark::benchmark)
    target_compile_definitions(${t} PRIVATE BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  endforeach()
  target_compile_options(tick_benchmark_wide PRIVATE -march=native)
  target_compile_options(tick_benchmark_avx2 PRIVATE -march=x86-64-v3)
  set_source_files_properties(bench/tick_benchmark_fast.cpp PROPERTIES
    COMPILE_OPTIONS "-march=native;-ffast-math;-ffp-contract=fast;-UEIGEN_DONT_VECTORIZE")
endif()
# A smoke run so the benchmark binary keeps working (one short repetition, no timing asserted).
add_test(NAME bench.tick_smoke COMMAND tick_benchmark --benchmark_filter=-Latency --benchmark_min_time=0.01)
set_tests_properties(bench.tick_smoke PROPERTIES LABELS runtime)
# Its positive control: on a blob that does not verify, the benchmark binary exits 1.
add_test(NAME bench.tick_corrupt_blob
  COMMAND ${BBIP_EXPECT_RUN} --rc 1 --match "blob does not verify"
          -- env BBIP_BENCH_CORRUPT_BLOB=1 $<TARGET_FILE:tick_benchmark> --benchmark_filter=-Latency
          --benchmark_min_time=0.01)
set_tests_properties(bench.tick_corrupt_blob PROPERTIES LABELS "runtime;honesty")

# The tiny 2-class model: dataset -> bbip train -> bbip-codegen -> its own firmware instantiation.
add_executable(make_toy_dataset tools/make_toy_dataset.cpp)
target_link_libraries(make_toy_dataset PRIVATE bbip_host bbip_warnings)
set(_toy ${CMAKE_CURRENT_BINARY_DIR}/toy)
add_custom_command(
  OUTPUT ${_toy}/toy.blob
  COMMAND make_toy_dataset ${_toy}/ds 2 12 2 3 5
  COMMAND bbip train --data ${_toy}/ds --config ${CMAKE_CURRENT_SOURCE_DIR}/data/toy_model.yaml --out ${_toy}/toy.blob
  DEPENDS make_toy_dataset bbip ${CMAKE_CURRENT_SOURCE_DIR}/data/toy_model.yaml
  COMMENT "training the tiny test model"
  VERBATIM)
add_custom_target(bbip_toy_blob DEPENDS ${_toy}/toy.blob)
bbip_add_model(bbip_model_toy ${_toy}/toy.blob toy)
add_executable(tiny_model_test firmware/tiny_model_test.cpp)
target_link_libraries(tiny_model_test PRIVATE bbip_host bbip_model_toy bbip_warnings GTest::gtest_main)
target_compile_definitions(tiny_model_test PRIVATE BBIP_TOY_DATASET="${_toy}/ds")
bbip_gtest_tests(tiny_model_test LABELS runtime)
# The exact-size controller and the replay's capacity shape agree bit for bit (three models).
add_executable(shape_test firmware/shape_test.cpp)
target_link_libraries(shape_test PRIVATE bbip_replay bbip_model_hug_default bbip_model_hug_default_bip
  bbip_model_toy bbip_warnings GTest::gtest_main)
target_compile_definitions(shape_test PRIVATE BBIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BBIP_TOY_DATASET="${_toy}/ds")
bbip_gtest_tests(shape_test LABELS architecture)
# Golden replay (PX4's change indicator): the committed switching demo through the committed
# default model must give the committed predictions to the last bit. After an intended change:
#   build/release/bin/bbip replay --model codegen/models/hug_default.blob \
#     --demo tests/golden/left_high_to_right_high_s01_d01.csv \
#     --out tests/golden/left_high_to_right_high_s01_d01.replay.csv
# and commit the new file with the reason.
set(_golden ${PROJECT_SOURCE_DIR}/tests/golden/left_high_to_right_high_s01_d01)
add_test(NAME golden.switching_replay
  COMMAND ${BBIP_CLI}/golden_replay.sh $<TARGET_FILE:bbip> ${PROJECT_SOURCE_DIR}/codegen/models/hug_default.blob
          ${_golden} default ${CMAKE_CURRENT_BINARY_DIR}/golden_replay.csv)
# The same demo with the frame-alone evidence (no look-ahead) and with the pure-class evidence
# too (no blend hypotheses): --evidence-lookahead 0 --class-smoothing 0 and --class-blends 0 are
# the evidences before the look-ahead and the blends were added. Until the default model changed
# (the outlier rule of issue 20) these files were bit for bit what the default gave before those
# additions (commits 751a611 and 0ef77cf); they are regenerated, like the default's, with each new
# default model.
add_test(NAME golden.switching_replay_frame_evidence
  COMMAND ${BBIP_CLI}/golden_replay.sh $<TARGET_FILE:bbip> ${PROJECT_SOURCE_DIR}/codegen/models/hug_default.blob
          ${_golden} frame_evidence ${CMAKE_CURRENT_BINARY_DIR}/golden_replay_frame.csv
          --evidence-lookahead 0 --class-smoothing 0)
add_test(NAME golden.switching_replay_pure_classes
  COMMAND ${BBIP_CLI}/golden_replay.sh $<TARGET_FILE:bbip> ${PROJECT_SOURCE_DIR}/codegen/models/hug_default.blob
          ${_golden} pure_classes ${CMAKE_CURRENT_BINARY_DIR}/golden_replay_pure.csv
          --evidence-lookahead 0 --class-smoothing 0 --class-blends 0)
# Replaying a directory of symlinked demos writes beside the output, never through the links
# (fs::relative resolved them once and overwrote the demos).
add_test(NAME cli.replay_symlinked_demos
  COMMAND ${BBIP_CLI}/replay_symlinked_demos.sh $<TARGET_FILE:bbip>
          ${PROJECT_SOURCE_DIR}/codegen/models/hug_default.blob ${_golden}.csv
          ${CMAKE_CURRENT_BINARY_DIR})
# Replaying a dataset's directory leaves out what is not a demo (its synth_truth.csv), by name.
add_test(NAME cli.replay_dataset_dir
  COMMAND ${BBIP_CLI}/replay_dataset_dir.sh $<TARGET_FILE:bbip>
          ${PROJECT_SOURCE_DIR}/codegen/models/hug_default.blob ${_golden}.csv
          ${CMAKE_CURRENT_BINARY_DIR})
# The committed default models are what the documented commands make (bit for bit).
add_test(NAME models.default_blobs_reproduce
  COMMAND ${BBIP_CLI}/default_blobs_reproduce.sh $<TARGET_FILE:bbip> ${CMAKE_CURRENT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/codegen/models)
# bbip codegen from the command line writes the two files.
add_test(NAME cli.codegen
  COMMAND ${BBIP_CLI}/codegen.sh $<TARGET_FILE:bbip> ${PROJECT_SOURCE_DIR}/codegen/models/hug_default.blob
          ${CMAKE_CURRENT_BINARY_DIR}/codegen_cli)
set_tests_properties(cli.replay_symlinked_demos cli.replay_dataset_dir golden.switching_replay
  golden.switching_replay_frame_evidence golden.switching_replay_pure_classes
  models.default_blobs_reproduce cli.codegen
  PROPERTIES LABELS runtime)


# Evaluation (issue 5): the ProMP baseline, the replay harness, and `bbip eval` end to end on small
# datasets. Both end-to-end runs train models of new dimensions, which the replay takes as they
# come (the path a user's own dataset takes).
bbip_add_gtest(eval_test LABELS eval SOURCES host_tools/eval_test.cpp LIBS bbip_eval)
set(_eval ${CMAKE_CURRENT_BINARY_DIR}/eval)
# Other class and DoF counts: 3 classes, 4 observed + 2 controlled, a switching folder, no robot,
# no compiler or cmake on PATH; the output path has a space and a quote in it (the evaluator runs
# shell commands on it).
add_test(NAME eval.other_dimensions
  COMMAND ${BBIP_CLI}/eval_other_dimensions.sh $<TARGET_FILE:bbip> $<TARGET_FILE:make_toy_dataset>
          "${_eval}/other dims'q" ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_results.py)
# The reduced evaluation of the hug benchmark: 3 people x 6 demos per class, 4 switching demos
# per transition (fixture reduced_hug: the tests below read its output).
add_test(NAME eval.reduced_hug
  COMMAND ${BBIP_CLI}/eval_reduced_hug.sh $<TARGET_FILE:bbip> ${_eval}/reduced_hug
          ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_results.py)
set_tests_properties(eval.other_dimensions eval.reduced_hug PROPERTIES LABELS eval TIMEOUT 900
  RUN_SERIAL TRUE)
set_tests_properties(eval.other_dimensions PROPERTIES LABELS "eval;architecture")
# --test-dir trains on every demo it is given; the report's unit comes from the config.
add_test(NAME data.eval_test_dir_trains_on_every_demo
  COMMAND ${BBIP_CLI}/eval_test_dir.sh $<TARGET_FILE:bbip> ${BBIP_EXPECT_RUN}
          $<TARGET_FILE:make_toy_dataset> ${_eval}/test_dir)
set_tests_properties(data.eval_test_dir_trains_on_every_demo PROPERTIES LABELS "data;eval"
  TIMEOUT 600)
# bbip eval --tune: cross-validation over the training demos, and both models trained with it.
add_test(NAME data.eval_tune_trains_with_what_it_chose
  COMMAND ${BBIP_CLI}/eval_tune.sh $<TARGET_FILE:bbip> ${BBIP_EXPECT_RUN}
          $<TARGET_FILE:make_toy_dataset> ${_eval}/tune)
# bbip tune runs its folds in parallel: it holds bus_timing (see the can tests).
set_tests_properties(data.eval_tune_trains_with_what_it_chose PROPERTIES LABELS "data;eval"
  TIMEOUT 600 RESOURCE_LOCK bus_timing)
# Time, not frames: any frame rate, jitter and gaps replay at the model's tick rate; the same hugs
# at 30, 40, 60 and 120 Hz give the same errors.
bbip_add_gtest(rate_test LABELS data SOURCES host_tools/rate_test.cpp LIBS bbip_eval)
bbip_add_gtest(outliers_test LABELS data SOURCES host_tools/outliers_test.cpp)
bbip_add_gtest(tune_test LABELS data SOURCES host_tools/tune_test.cpp LIBS bbip_eval
  LOCK bus_timing)
# Under the sanitizers the lowest rate and the reference only: the code is the same at 40 and 60.
if(BBIP_SANITIZE)
  set(_rates "30 120")
else()
  set(_rates "30 40 60 120")
endif()
add_test(NAME data.same_hugs_at_any_rate
  COMMAND ${BBIP_CLI}/rates.sh $<TARGET_FILE:bbip> ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_rates.py
          ${_eval}/rates ${_rates})
set_tests_properties(data.same_hugs_at_any_rate PROPERTIES LABELS data TIMEOUT 900)
set_tests_properties(eval.reduced_hug PROPERTIES FIXTURES_SETUP reduced_hug)
# Bad input to the evaluator: a --test-dir with a non-finite value fails with the located message
# (exit code 1) before anything is trained; an unknown method is named.
add_test(NAME eval.rejects_bad_input
  COMMAND ${BBIP_CLI}/eval_rejects_bad_input.sh $<TARGET_FILE:bbip> ${BBIP_EXPECT_RUN} ${_cli_out}
          ${CMAKE_CURRENT_SOURCE_DIR}/data/broken_dataset ${_eval}/bad_input)
set_tests_properties(eval.rejects_bad_input PROPERTIES LABELS eval FIXTURES_REQUIRED small_dataset)
# Command speeds of the reduced run's traces (switching and non-switching): the script runs, and
# the demonstrated robot stays within the URDF's velocity limits (the simulator's promise; 1e-3
# for the traces' 6 decimals).
add_test(NAME eval.command_speed
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/host_tools/scripts/command_speed.py
          ${_eval}/reduced_hug/out/traces ${_eval}/reduced_hug/out/traces/non_switching
          --max-peak truth=1.001)
set_tests_properties(eval.command_speed PROPERTIES LABELS eval FIXTURES_REQUIRED reduced_hug)
# The information floor of the reduced run's switching demos (their unswitched twins): it grows
# with the marker deviation that counts as seen, and every method's MSE lies above it; the
# table over time since the switch reads the eval's traces.
add_test(NAME eval.switch_bound
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/host_tools/scripts/switch_bound.py
          --data ${_eval}/reduced_hug/ds --unswitched ${_eval}/reduced_hug/twins
          --eval ${_eval}/reduced_hug/out --json ${_eval}/reduced_hug/switch_bound.json --check
          --aligned)
set_tests_properties(eval.switch_bound PROPERTIES LABELS eval FIXTURES_REQUIRED reduced_hug)
# The comparison over training seeds (seed_comparison.py): known answers on made-up runs (a
# method above or below B-BIP on every demo, seeds that scatter, B-BIP over several filter
# seeds, one person carrying the difference), and on the reduced run its difference is the one
# in results.json.
add_test(NAME eval.seed_comparison
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_seed_comparison.py
          ${_eval}/reduced_hug/out)
set_tests_properties(eval.seed_comparison PROPERTIES LABELS eval FIXTURES_REQUIRED reduced_hug)
# --filter-seed reaches the firmware filter: seed 1 gives the reduced run's B-BIP rows byte for
# byte (it is the default), seed 2 other ones. Both runs write to one --out, so the firmware
# replay for the reduced model's dimensions is built once.
add_test(NAME eval.filter_seed
  COMMAND ${BBIP_CLI}/eval_filter_seed.sh $<TARGET_FILE:bbip> ${_eval}/reduced_hug)
set_tests_properties(eval.filter_seed PROPERTIES LABELS eval FIXTURES_REQUIRED reduced_hug)

# Honesty (issue 18): checks that the suite and the docs say what is true, each one able to fail.
# `ctest -L honesty` runs them. The gtest checks among them run again here under their own names
# (each must run exactly one test, so a renamed test cannot match none).
function(bbip_honesty_gtest name target filter)
  add_test(NAME honesty.${name}
    COMMAND ${BBIP_EXPECT_RUN} --match "^\\[  PASSED  \\] 1 test\\.$"
            -- $<TARGET_FILE:${target}> --gtest_filter=${filter})
  set_tests_properties(honesty.${name} PROPERTIES LABELS honesty)
endfunction()
# In the sanitizer presets they run with their whole binaries (bbip_gtest_tests), not again.
if(NOT BBIP_SANITIZE)
  bbip_honesty_gtest(fk_vs_kdl_committed_robot kinematics_test
    Kinematics.MatchesKdlOnCommittedRobotRandomJoints)
  bbip_honesty_gtest(float_vs_double filter_test
    Runtime.DoublePrecisionInstantiationAgreesWithFloat)
  bbip_honesty_gtest(arms_two_cm_apart synth_test Synth.WithinJointLimitsAndArmsApart)
  bbip_honesty_gtest(truth_file_lists_glitches synth_test Synth.TruthFileListsEveryGlitchWhereItIs)
  bbip_honesty_gtest(outlier_rule_drops_glitches_only train_test Train.InjectedGlitchesAreDropped)
  bbip_honesty_gtest(alloc_counter_sees_every_allocator alloc_test
    NoHeap.TheCounterSeesEveryAllocator)
endif()
# The headline result on the reduced evaluation: B-BIP's switching MSE at most 0.7 x BIP's (seed
# 1 gives 0.378, the default set 0.462; synth seeds 1-6 of the reduced set 0.20-0.69,
# docs/testing.md), with the report's bootstrap interval around the ratio.
add_test(NAME honesty.switching_headline
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_results.py
          ${_eval}/reduced_hug/out --methods B-BIP,BIP --sets switching
          --bbip-over-bip-max switching=0.7)
set_tests_properties(honesty.switching_headline PROPERTIES LABELS "eval;honesty"
  FIXTURES_REQUIRED reduced_hug)
# Every test has a label, reads other tests' output only through a fixture, and checks exit
# codes; and the check itself finds each of those problems in a made-up listing.
add_test(NAME honesty.test_properties
  COMMAND ${BBIP_CLI}/test_properties.sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_test_properties.py
          ${CMAKE_BINARY_DIR} ${BBIP_EXPECT_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/data/ctest_bad_properties.json)
# scripts/test.sh fails on a skip that does not say why (scripts/check_skips.py over ctest's
# JUnit file): an explained skip passes, a bare one and a disabled test fail.
add_test(NAME honesty.skip_check
  COMMAND ${BBIP_CLI}/skip_check.sh ${PROJECT_SOURCE_DIR}/scripts/check_skips.py ${BBIP_EXPECT_RUN}
          ${CMAKE_CURRENT_SOURCE_DIR}/data/junit)
set_tests_properties(honesty.test_properties honesty.skip_check PROPERTIES LABELS honesty)
# The numbers the README and docs quote that are cheap to remeasure (scripts/doc_numbers.py):
# the main job's printout, the golden replays, float vs double, FK vs KDL, instructions per
# tick. In the release build only: the sanitizers change the instruction count.
if(NOT BBIP_SANITIZE)
  add_test(NAME honesty.doc_numbers
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/doc_numbers.py --build ${CMAKE_BINARY_DIR})
  # It runs the main job, whose bus hug times the guest at 120 Hz: it holds the can tests' lock.
  set_tests_properties(honesty.doc_numbers PROPERTIES LABELS honesty TIMEOUT 900
    RESOURCE_LOCK bus_timing)
endif()

# Architecture (issue 19). A firmware-only build stands alone: -DBBIP_BUILD_HOST_TOOLS=OFF
# configures without the host tools and builds the board application and the replay harness;
# code generation runs this build's bbip-codegen by path (BBIP_CODEGEN), as a cross build does.
# The firmware's tests in a firmware-only build run in the aarch64 and cortex-m7 presets.
if(NOT BBIP_SANITIZE)
  add_test(NAME architecture.firmware_only_build
    COMMAND ${BBIP_CLI}/firmware_only_build.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/firmware_only
            $<TARGET_FILE:bbip-codegen> ${CMAKE_CXX_COMPILER})
  set_tests_properties(architecture.firmware_only_build PROPERTIES LABELS architecture
    TIMEOUT 900)
endif()
