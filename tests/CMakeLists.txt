# Unit tests. The same sources build for the host (CppUTest, leak detection on) and for each
# Cortex-M board (the harness in target_harness/, run inside QEMU by ctest).

if(CMAKE_CROSSCOMPILING)
  add_library(wiper_target_harness STATIC target_harness/target_test.cpp)
  target_include_directories(wiper_target_harness PUBLIC target_harness support)
  target_compile_definitions(wiper_target_harness PUBLIC WIPER_TARGET_TESTS)
  target_link_libraries(wiper_target_harness PUBLIC wiper_hal wiper_board_interface
    PRIVATE wiper_warnings)
  add_library(wiper_test_main OBJECT target_harness/target_main.cpp)
  target_link_libraries(wiper_test_main PUBLIC wiper_target_harness PRIVATE wiper_warnings)
else()
  # Debian 12's CppUTestConfig.cmake computes its prefix wrongly (/usr/lib/include), so find
  # the headers and archives directly and describe them as imported targets.
  find_path(WIPER_CPPUTEST_INCLUDE_DIR CppUTest/TestHarness.h REQUIRED)
  find_library(WIPER_CPPUTEST_LIBRARY CppUTest REQUIRED)
  find_library(WIPER_CPPUTEST_EXT_LIBRARY CppUTestExt REQUIRED)
  add_library(wiper_cpputest STATIC IMPORTED)
  set_target_properties(wiper_cpputest PROPERTIES IMPORTED_LOCATION ${WIPER_CPPUTEST_LIBRARY})
  target_include_directories(wiper_cpputest SYSTEM INTERFACE ${WIPER_CPPUTEST_INCLUDE_DIR})
  add_library(wiper_cpputest_ext STATIC IMPORTED)
  set_target_properties(wiper_cpputest_ext PROPERTIES IMPORTED_LOCATION ${WIPER_CPPUTEST_EXT_LIBRARY})
  target_link_libraries(wiper_cpputest_ext INTERFACE wiper_cpputest)
  # OBJECT, not STATIC: host_assert.cpp must win over the host board's weak assertion handler.
  add_library(wiper_test_main OBJECT support/host_main.cpp support/host_assert.cpp)
  target_include_directories(wiper_test_main PUBLIC support)
  target_link_libraries(wiper_test_main PUBLIC wiper_cpputest_ext wiper_algo_core
    PRIVATE wiper_warnings)
  target_compile_options(wiper_test_main PUBLIC
    -include${CMAKE_CURRENT_SOURCE_DIR}/support/cpputest_new_macros.hpp)
  if(WIPER_SANITIZE)
    # Under clang's AddressSanitizer CppUTest's header turns its new/delete macros off itself,
    # with a warning (-Werror): say so up front. The library's leak check still runs (the
    # platform.host_guards_fail_tests probe), and LeakSanitizer checks at exit.
    target_compile_definitions(wiper_test_main PUBLIC CPPUTEST_MEM_LEAK_DETECTION_DISABLED)
  endif()
endif()

set(WIPER_EXPECT_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/cmake/expect.cmake)

# The suites a board other than the m4 builds and runs (every suite with -DWIPER_ALL_SUITES=ON):
# on the m7 (double-precision FPU) and the m3 (no FPU: software float and the Q7.24 generator)
# the primitives' numerics and the board's own code; the control law, planner and firmware
# suites run on the m4 and the host, and the m7's law runs in its firmware in the loop.
option(WIPER_ALL_SUITES "Every unit-test suite on every board" OFF)
if(WIPER_BOARD STREQUAL "mps2-an500" OR WIPER_BOARD STREQUAL "mps2-an385")
  set(WIPER_BOARD_SUITES algo_tests hal_tests board_tests)
endif()

# wiper_add_unit_tests(<name> SOURCES <files> LIBRARIES <libs>): one test executable (host) or
# image (target), registered with ctest. On target ctest prepends QEMU (the emulator).
# SPLIT <name substring>...: on the host, each as a ctest entry of its own (${name}.<substring>)
# and the rest as ${name}, so a long suite's halves run side by side (ctest -j).
# On the m7 and the m3 only the suites whose code runs differently there (WIPER_BOARD_SUITES):
# the rest is the same code the m4 runs, bit for bit (-ffp-contract=off; software float is IEEE
# single too), and compiling and running it again was a sixth of CI's time.
function(wiper_add_unit_tests name)
  if(NOT WIPER_UNIT_TESTS)
    return()
  endif()
  if(DEFINED WIPER_BOARD_SUITES AND NOT WIPER_ALL_SUITES AND NOT name IN_LIST WIPER_BOARD_SUITES)
    return()
  endif()
  cmake_parse_arguments(arg "" "" "SOURCES;LIBRARIES;SPLIT" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBRARIES} wiper_test_main wiper_warnings)
  wiper_image(${name})
  if(NOT CMAKE_CROSSCOMPILING)
    set(rest)
    foreach(part IN LISTS arg_SPLIT)
      add_test(NAME ${name}.${part} COMMAND ${name} -v -n ${part})
      # COST: the long parts start first (a fresh clone has no timings for ctest to go by).
      set_tests_properties(${name}.${part} PROPERTIES TIMEOUT 300 LABELS unit COST 100)
      list(APPEND rest --except ${part})
    endforeach()
    add_test(NAME ${name} COMMAND ${name} -v ${rest})
    if(arg_SPLIT)
      set_tests_properties(${name} PROPERTIES COST 100)
    endif()
  elseif(WIPER_RUN_IN_QEMU)
    add_test(NAME ${name} COMMAND ${name})
  else()
    return()  # a board QEMU cannot run: the image is built and budget-checked only
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS unit)
endfunction()

# wiper_add_expect_test(<name> COMMAND <args> EXIT <n|nonzero> OUTPUT <regex>...)
function(wiper_add_expect_test name)
  cmake_parse_arguments(arg "" "EXIT;INPUT" "COMMAND;OUTPUT" ${ARGN})
  list(JOIN arg_COMMAND "|" joined)
  set(defines -DCOMMAND=${joined} -DEXPECT_EXIT=${arg_EXIT})
  if(arg_INPUT)
    list(APPEND defines -DINPUT=${arg_INPUT})
  endif()
  set(i 1)
  foreach(regex IN LISTS arg_OUTPUT)
    list(APPEND defines "-DEXPECT_OUTPUT_${i}=${regex}")
    math(EXPR i "${i} + 1")
  endforeach()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${defines} -P ${WIPER_EXPECT_SCRIPT})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS platform)
endfunction()

if(CMAKE_CROSSCOMPILING AND NOT WIPER_RUN_IN_QEMU)
  # A board QEMU cannot run (the stm32h743): its firmware image is built and budget-checked
  # (platform/); the test and bench images are the QEMU boards' sources again and not built.
  add_subdirectory(platform)
  return()
endif()

# One folder of tests per algo module (tests/algo/<module>/, as algo/<module>/); each image links
# only the modules its tests use. Images are split so each keeps within a test image's RAM budget.
wiper_add_unit_tests(algo_tests
  SOURCES algo/core/status_test.cpp algo/core/result_test.cpp algo/core/static_vector_test.cpp
          algo/core/double_buffer_test.cpp
          algo/core/fixed_point_test.cpp algo/core/scalar_math_test.cpp
          algo/primitives/phase_oscillator_test.cpp algo/primitives/ijspeert_oscillator_test.cpp
          algo/primitives/kernel_model_test.cpp algo/primitives/kernel_fit_test.cpp
          algo/primitives/planar_transform_test.cpp algo/primitives/second_order_filter_test.cpp
          algo/primitives/trajectory_generator_test.cpp algo/primitives/period_extraction_test.cpp
  LIBRARIES wiper_algo_primitives)
wiper_add_unit_tests(planner_tests
  SOURCES algo/geometry/convex_hull_test.cpp algo/geometry/polygon_test.cpp
          algo/geometry/convex_raster_test.cpp algo/geometry/swept_raster_test.cpp
          algo/planner/region_test.cpp
          algo/planner/coverage_map_test.cpp algo/planner/raster_resolution_test.cpp
  LIBRARIES wiper_algo_planner)
wiper_add_unit_tests(layout_tests
  SOURCES algo/geometry/hull_simplification_test.cpp algo/planner/footprint_sprites_test.cpp
          algo/planner/layout_annealing_test.cpp algo/planner/swept_sprites_test.cpp
  LIBRARIES wiper_algo_planner)
wiper_add_unit_tests(wiping_planner_tests
  SOURCES algo/planner/wiping_planner_test.cpp
  LIBRARIES wiper_algo_planner)
# (The lattice start's tests live here for the target's RAM: layout_tests is near its budget.)
wiper_add_unit_tests(route_tests
  SOURCES algo/planner/transition_routes_test.cpp algo/planner/lattice_start_test.cpp
  LIBRARIES wiper_algo_planner)
wiper_add_unit_tests(ordering_tests
  SOURCES algo/planner/ordering_test.cpp algo/planner/stroke_entries_test.cpp
  LIBRARIES wiper_algo_planner)
# The arm's rigid-body model and the impedance law's design in double (their analytic checks;
# the firmware runs them in float): on the host and on the double-precision target, the m7 (with
# WIPER_ALL_SUITES). The m4 and m3 (double in software) leave them out: half of their test
# images' compile time.
set(double_model_tests)
if(NOT CMAKE_CROSSCOMPILING OR WIPER_BOARD STREQUAL "mps2-an500")
  set(double_model_tests algo/control/arm_dynamics_test.cpp
      algo/control/cartesian_impedance_test.cpp algo/control/damping_design_test.cpp
      algo/control/contact_force_observer_test.cpp)
endif()
wiper_add_unit_tests(arm_tests
  SOURCES algo/control/kinematic_chain_test.cpp algo/control/table_frame_test.cpp
          algo/control/reach_check_test.cpp
  LIBRARIES wiper_algo_control)
wiper_add_unit_tests(control_tests
  SOURCES ${double_model_tests} algo/control/torque_limiter_test.cpp
          algo/control/plan_executor_test.cpp algo/control/plan_duration_test.cpp
          algo/control/normal_force_loop_test.cpp
  LIBRARIES wiper_algo_control)

wiper_add_unit_tests(hal_tests
  SOURCES hal/console_stream_test.cpp hal/bus_frame_test.cpp hal/bus_link_test.cpp
          hal/bus_closed_loop_test.cpp hal/bus_stream_test.cpp hal/ram_flash_test.cpp
          hal/record_store_test.cpp hal/sim_link_records_test.cpp
  LIBRARIES wiper_hal_mock)

wiper_add_unit_tests(firmware_tests
  SOURCES firmware/stroke_recorder_test.cpp firmware/stored_data_test.cpp
          firmware/console_command_test.cpp
          firmware/stroke_learner_test.cpp firmware/wiped_record_test.cpp
          firmware/wipe_progress_test.cpp firmware/boot_count_test.cpp
          firmware/board_settings_test.cpp firmware/stroke_library_test.cpp
          firmware/records_test.cpp firmware/main_loop_watch_test.cpp
  LIBRARIES wiper_firmware_app wiper_hal_mock)

wiper_add_unit_tests(board_tests
  SOURCES board/board_test.cpp board/byte_ring_test.cpp
  LIBRARIES wiper_board_interface)
if(TARGET board_tests)
  target_include_directories(board_tests PRIVATE ${PROJECT_SOURCE_DIR}/board/cortex-m)
endif()
if(NOT CMAKE_CROSSCOMPILING)
  wiper_add_unit_tests(pty_tests
    SOURCES board/pty_transport_test.cpp
    LIBRARIES wiper_hal)
  # The control loop against a scripted link. Host only: it instantiates the whole law once more
  # (35 s a board to compile); on target the loop runs in the firmware in the loop (m4).
  wiper_add_unit_tests(control_loop_tests
    SOURCES algo/control/control_loop_test.cpp
    LIBRARIES wiper_algo_control)
  # The board application against the simulated arm, over the command protocol. The command ×
  # state table is half its time (a teach, a learn and a plan for each state), the named strokes'
  # seven teaches a sixth; the resume's and the settings' wipes are long too. Each runs beside
  # the rest (the rest alone took 300 s under the sanitizers in a clean CI run).
  wiper_add_unit_tests(application_tests
    SOURCES firmware/application_test.cpp
    LIBRARIES wiper_firmware_app wiper_sim
    SPLIT EveryCommandInEveryState NamedStrokes ResumeContinues TheSettingsAreValidated)
  # The rigid-body arm in double with the whole control law: seconds of simulated time.
  wiper_add_unit_tests(simulated_arm_tests
    SOURCES sim/simulated_arm_test.cpp
    LIBRARIES wiper_sim)
endif()

# The bus over the board's real UART against the host's simulated joints (QEMU boards only;
# needs the host preset's arm_sim, which scripts/test builds first).
if(CMAKE_CROSSCOMPILING)
  add_executable(bus_uart_probe bus/bus_uart_probe.cpp)
  target_link_libraries(bus_uart_probe PRIVATE wiper_hal wiper_warnings)
  wiper_image(bus_uart_probe)
endif()
if(WIPER_RUN_IN_QEMU)
  find_program(WIPER_HOST_PYTHON python3 REQUIRED)
  add_test(NAME bus.uart_against_simulated_joints
    COMMAND ${WIPER_HOST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bus/bus_uart_test.py
            ${PROJECT_SOURCE_DIR}/build/host/bin/arm_sim $<TARGET_FILE:bus_uart_probe>
            ${WIPER_QEMU} ${WIPER_QEMU_ARGS})
  # RUN_SERIAL: the pty carries a byte per QEMU main-loop iteration, and a second test beside it
  # slows that below the link's answer rate (seen on the m3: HOLD after 4 missed answers).
  # Label board too: it bounds the bus's interrupts a cycle (issue 21).
  set_tests_properties(bus.uart_against_simulated_joints PROPERTIES LABELS "bus;board"
    TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# Firmware in the loop (issue 7; paced by the tick interrupt and deterministic since issue 16):
# the application image in QEMU against the host's simulated LWR4 with a scripted person, over
# the command protocol on the simulation link (tests/sil/sil_test.py), each recording run twice
# and its figures compared. On the m4 both recordings; on the m7 the shipped one, once (the
# same code on a faster core: its own worst tick). The worst tick's gates are the figures
# measured (docs/firmware.md, "Tick budget") with 5 % headroom, within the 20,000-instruction
# goal: a regression fails.
set(sil_script ${CMAKE_CURRENT_SOURCE_DIR}/sil/sil_test.py)
set(sil_arm ${PROJECT_SOURCE_DIR}/build/host/bin/arm_sim)
set(sil_shipped_recording ${CMAKE_CURRENT_SOURCE_DIR}/tools/data/elliptic_stroke.csv)
if(WIPER_RUN_IN_QEMU AND WIPER_BOARD STREQUAL "mps2-an386")
  set(sil_tick_gate 20000)
  add_test(NAME sil.teach_learn_plan_wipe
    COMMAND ${WIPER_HOST_PYTHON} ${sil_script} ${sil_arm} $<TARGET_FILE:wiper-firmware> m4
            ${sil_shipped_recording} --tick-budget ${sil_tick_gate} --runs 2)
  set_tests_properties(sil.teach_learn_plan_wipe PROPERTIES LABELS "sil;perf" TIMEOUT 600)
  # The board planning for a 2 cm tool (`tool 0.02`: the swept footprint), then `rewipe` from
  # its own record (issue 18): >= 99 % in one pass, >= 99.9 % after the re-wipe, the force
  # held in both. Once: the runs above check that a run repeats.
  add_test(NAME sil.tool_plans_its_sweep_and_rewipes_what_it_missed
    COMMAND ${WIPER_HOST_PYTHON} ${sil_script} ${sil_arm} $<TARGET_FILE:wiper-firmware> m4
            ${sil_shipped_recording} --tick-budget ${sil_tick_gate} --tool 0.02)
  set_tests_properties(sil.tool_plans_its_sweep_and_rewipes_what_it_missed PROPERTIES
    LABELS "sil;perf" TIMEOUT 600)
  # Faults end to end (issue 19): a wipe stopped, cut by a bus dropout and its FAULT, and
  # reset by QEMU's system reset mid-stroke, continued by `resume` each time: every copy wiped
  # once, the records and the retained progress intact after the reset.
  add_test(NAME sil.faults_stop_dropout_and_reset_resume
    COMMAND ${WIPER_HOST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sil/faults_test.py ${sil_arm}
            $<TARGET_FILE:wiper-firmware> m4 ${sil_shipped_recording})
  set_tests_properties(sil.faults_stop_dropout_and_reset_resume PROPERTIES
    LABELS "sil;faults" TIMEOUT 300)
  # A second recording (a robot's circles on a car rim, ~2.6 s a period) on a table with a
  # keep-out, where CI lays the shared recordings beside the clone.
  set(sil_second_recording ${PROJECT_SOURCE_DIR}/../shared/data/robot_wipe_circles.csv)
  if(EXISTS ${sil_second_recording})
    add_test(NAME sil.second_recording_around_a_keep_out
      COMMAND ${WIPER_HOST_PYTHON} ${sil_script} ${sil_arm} $<TARGET_FILE:wiper-firmware> m4
              ${sil_second_recording}
              --region ${CMAKE_CURRENT_SOURCE_DIR}/sil/data/table_with_keep_out.json
              --tick-budget ${sil_tick_gate} --runs 2)
    set_tests_properties(sil.second_recording_around_a_keep_out PROPERTIES LABELS "sil;perf"
      TIMEOUT 600)
  endif()
elseif(WIPER_RUN_IN_QEMU AND WIPER_BOARD STREQUAL "mps2-an500")
  add_test(NAME sil.teach_learn_plan_wipe_on_the_m7
    COMMAND ${WIPER_HOST_PYTHON} ${sil_script} ${sil_arm} $<TARGET_FILE:wiper-firmware> m7
            ${sil_shipped_recording} --tick-budget 18750)
  set_tests_properties(sil.teach_learn_plan_wipe_on_the_m7 PROPERTIES LABELS "sil;perf"
    TIMEOUT 600)
endif()

add_subdirectory(platform)

# Benchmarks (run by scripts/bench, never by ctest) and their performance gates; not in the
# sanitizer build.
if(NOT WIPER_SANITIZE)
  include(bench/benchmarks.cmake)
endif()

# docs/architecture.md's module graph is the one CMake builds, and every link keeps the rules.
if(NOT CMAKE_CROSSCOMPILING)
  find_program(WIPER_PYTHON python3 REQUIRED)
  add_test(NAME docs.module_graph
    COMMAND ${WIPER_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/module_graph
            --check ${PROJECT_SOURCE_DIR}/docs/architecture.md)
  set_tests_properties(docs.module_graph PROPERTIES LABELS docs TIMEOUT 120)
endif()

# The `wipe` command line (the host preset): its contracts, on the shared recordings where
# present (CI lays shared/ beside the clone) and on the fixtures in tools/data. Not under the
# sanitizers: the tools' readers of outside input run under ASan and UBSan in the fuzz preset
# (host_input_fuzz), and `wipe` was a fifth of the sanitizer build's compile time.
if(NOT CMAKE_CROSSCOMPILING AND NOT WIPER_SANITIZE)
  add_test(NAME tools.wipe_learn
    COMMAND ${WIPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/wipe_learn_test.py
            $<TARGET_FILE:wipe> ${PROJECT_SOURCE_DIR}/../shared/data)
  set_tests_properties(tools.wipe_learn PROPERTIES LABELS tools TIMEOUT 300)
  add_test(NAME tools.wipe_frame
    COMMAND ${WIPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/wipe_frame_test.py
            $<TARGET_FILE:wipe>)
  set_tests_properties(tools.wipe_frame PROPERTIES LABELS tools TIMEOUT 300)
  add_test(NAME tools.wipe_cli
    COMMAND ${WIPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/wipe_cli_test.py $<TARGET_FILE:wipe>)
  set_tests_properties(tools.wipe_cli PROPERTIES LABELS tools TIMEOUT 300)
  add_test(NAME tools.wipe_plan
    COMMAND ${WIPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/wipe_plan_test.py
            $<TARGET_FILE:wipe> $<TARGET_FILE:plan_judge>)
  set_tests_properties(tools.wipe_plan PROPERTIES LABELS tools TIMEOUT 600)
  # Issue 17's planner quality on the real geometry: 6 tables × 3 seeds, judged by plan_judge
  # at 1 mm; no time budget, so the plans are the seeds' own (a slow machine changes nothing).
  add_test(NAME tools.planner_quality
    COMMAND ${WIPER_PYTHON} ${PROJECT_SOURCE_DIR}/tools/bench/planner_quality.py
            $<TARGET_FILE:wipe> $<TARGET_FILE:plan_judge>
            ${PROJECT_SOURCE_DIR}/tools/wipe/data/demo_stroke.csv --seeds 3
            --only bench_top,counter_l,desk,round_900,round_with_vase,skewed --assert
            --bounds ${CMAKE_CURRENT_SOURCE_DIR}/tools/planner_quality_bounds.json
            -- --budget-ms 0)
  set_tests_properties(tools.planner_quality PROPERTIES LABELS tools TIMEOUT 900)
  add_test(NAME tools.wipe_sim
    COMMAND ${WIPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/wipe_sim_test.py $<TARGET_FILE:wipe>)
  set_tests_properties(tools.wipe_sim PROPERTIES LABELS tools TIMEOUT 600)
  add_test(NAME tools.wipe_demo
    COMMAND ${WIPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/wipe_demo_test.py $<TARGET_FILE:wipe>)
  set_tests_properties(tools.wipe_demo PROPERTIES LABELS tools TIMEOUT 900)
endif()
