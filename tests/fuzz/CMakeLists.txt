# libFuzzer fuzzers of every decoder and parser of outside data (issue 19), built by the fuzz
# preset alone (clang, AddressSanitizer and UndefinedBehaviorSanitizer; the top-level
# CMakeLists.txt builds only algo/, hal/ and these then). Each checks properties against an
# independent expectation (a round trip, a reference split, the C library's number reading),
# not only that nothing crashes. ctest runs each for a fixed count of executions (RUNS: a few
# seconds each) with a fixed seed from its committed corpus (tests/fuzz/corpus/NAME), so a run
# is the same every time; a long campaign: scripts/fuzz.
set(WIPER_FUZZ_RUNS_FACTOR 1 CACHE STRING "Scales every fuzzer's ctest execution count")

function(wiper_fuzzer name)
  cmake_parse_arguments(FUZZER "" "RUNS" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${name}.cpp fuzz_assert.cpp ${FUZZER_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${FUZZER_LIBRARIES} wiper_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  math(EXPR runs "${FUZZER_RUNS} * ${WIPER_FUZZ_RUNS_FACTOR}")
  add_test(NAME fuzz.${name}
    COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}> -DRUNS=${runs}
            -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
            -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch/${name}
            -DARTIFACTS=${CMAKE_CURRENT_BINARY_DIR}/found/${name}-
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

set(firmware_dir ${PROJECT_SOURCE_DIR}/firmware)
wiper_fuzzer(bus_frame_fuzz RUNS 1000000 LIBRARIES wiper_hal)
wiper_fuzzer(cobs_fuzz RUNS 100000 LIBRARIES wiper_hal)
wiper_fuzzer(command_line_fuzz RUNS 40000 SOURCES ${firmware_dir}/console_command.cpp
             LIBRARIES wiper_hal)
target_include_directories(command_line_fuzz PRIVATE ${firmware_dir})
wiper_fuzzer(record_store_fuzz RUNS 100000 LIBRARIES wiper_hal_mock)
wiper_fuzzer(stored_payload_fuzz RUNS 1000000 SOURCES ${firmware_dir}/stored_data.cpp
             ${firmware_dir}/stroke_library.cpp ${firmware_dir}/wipe_progress.cpp
             ${firmware_dir}/board_settings.cpp
             LIBRARIES wiper_hal wiper_algo_control)
target_include_directories(stored_payload_fuzz PRIVATE ${firmware_dir})
wiper_fuzzer(region_fuzz RUNS 50000 LIBRARIES wiper_algo_planner)
wiper_fuzzer(period_extraction_fuzz RUNS 8000 LIBRARIES wiper_hal wiper_algo_control)
target_include_directories(period_extraction_fuzz PRIVATE ${firmware_dir})
wiper_fuzzer(kernel_fit_fuzz RUNS 1500 LIBRARIES wiper_hal wiper_algo_control)
target_include_directories(kernel_fit_fuzz PRIVATE ${firmware_dir})
wiper_fuzzer(stroke_learn_fuzz RUNS 200
             SOURCES ${firmware_dir}/stroke_learner.cpp ${firmware_dir}/stored_data.cpp
             LIBRARIES wiper_hal wiper_algo_control)
target_include_directories(stroke_learn_fuzz PRIVATE ${firmware_dir})
# Half its time went to libFuzzer's comparison tracing in the fit's and Eigen's loops: the
# edges still guide it (its inputs are numbers, not magic values) at twice the rate.
target_compile_options(stroke_learn_fuzz PRIVATE -fno-sanitize-coverage=trace-cmp)
find_package(nlohmann_json 3.10 REQUIRED)
set(tools_common ${PROJECT_SOURCE_DIR}/tools/common)
wiper_fuzzer(host_input_fuzz RUNS 100000
             SOURCES ${tools_common}/csv_table.cpp ${tools_common}/json_input.cpp
                     ${tools_common}/command_line.cpp ${tools_common}/quote_input.cpp
             LIBRARIES wiper_algo_geometry wiper_hal nlohmann_json::nlohmann_json)
target_include_directories(host_input_fuzz PRIVATE ${tools_common})
