# Platform tests: the firmware image runs and self-checks; on target, the harness, the fault
# handlers and the no-heap gate are each shown to fail the way they must; the budgets hold.

set(firmware $<TARGET_FILE:wiper-firmware>)
# The firmware runs its application after the self-check until the command port says `exit`:
# the commands come from a file on stdin (QEMU: wired to UART1, the command port).
set(exit_commands ${CMAKE_CURRENT_SOURCE_DIR}/exit_commands.txt)
if(WIPER_RUN_IN_QEMU)
  set(qemu ${WIPER_QEMU} ${WIPER_QEMU_ARGS})
  wiper_add_expect_test(firmware.self_check
    COMMAND ${qemu} -serial none -serial stdio -kernel ${firmware} INPUT ${exit_commands}
    EXIT 0 OUTPUT "on ${WIPER_BOARD}" "self-check passed" "application: ready"
                  "ok status state=idle" "ok exit"
                  "stack: [0-9]+ of [0-9]+ bytes used, guard 512 bytes")
  # The UART driver, seen from outside: QEMU's UART0 (the joint bus) to a file, which must hold
  # the self-check's idle fill and nothing else (issue 21: it was a line of text).
  find_program(WIPER_PYTHON python3 REQUIRED)
  add_test(NAME firmware.uart_output
    COMMAND ${WIPER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/uart_idle_fill_test.py ${qemu}
            -- ${firmware} ${exit_commands})
elseif(NOT CMAKE_CROSSCOMPILING AND WIPER_UNIT_TESTS)
  wiper_add_expect_test(firmware.self_check
    COMMAND ${firmware} INPUT ${exit_commands}
    EXIT 0 OUTPUT "on host" "self-check passed" "ok status state=idle" "ok exit")
endif()

if(NOT CMAKE_CROSSCOMPILING)
  add_executable(host_guard_probe host_guard_probe.cpp)
  target_link_libraries(host_guard_probe PRIVATE wiper_test_main wiper_warnings)
  wiper_add_expect_test(platform.host_guards_fail_tests
    COMMAND $<TARGET_FILE:host_guard_probe> -v
    EXIT nonzero
    OUTPUT "LeakIsReported[^\n]*\n[^\n]*Memory leak\\(s\\) found"
           "assertion failed: is_malloc_allowed"
           "Errors \\(2 failures, 2 tests")
  if(WIPER_SANITIZE)
    add_executable(sanitizer_probe sanitizer_probe.cpp)
    target_link_libraries(sanitizer_probe PRIVATE wiper_warnings)
    wiper_add_expect_test(platform.ubsan_stops_undefined_behaviour
      COMMAND $<TARGET_FILE:sanitizer_probe> ubsan
      EXIT nonzero OUTPUT "runtime error: signed integer overflow")
    wiper_add_expect_test(platform.asan_stops_bad_access
      COMMAND $<TARGET_FILE:sanitizer_probe> asan
      EXIT nonzero OUTPUT "AddressSanitizer: stack-buffer-overflow")
  endif()
  # A module boundary: a target that links algo's core only cannot include the planner's headers.
  # EXCLUDE_FROM_ALL: only this test builds it, and the build is expected to fail.
  add_executable(module_boundary_probe EXCLUDE_FROM_ALL module_boundary_probe.cpp)
  target_link_libraries(module_boundary_probe PRIVATE wiper_algo_core wiper_warnings)
  wiper_add_expect_test(platform.module_boundary_refuses_an_unlinked_include
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target module_boundary_probe
    EXIT nonzero
    OUTPUT "algo/planner/region.hpp('? file not found|: No such file or directory)")
  set_tests_properties(platform.module_boundary_refuses_an_unlinked_include PROPERTIES
    RUN_SERIAL TRUE)
  return()
endif()

add_executable(harness_failure_probe harness_failure_probe.cpp)
target_link_libraries(harness_failure_probe PRIVATE wiper_test_main wiper_warnings)
wiper_image(harness_failure_probe)
add_executable(hard_fault_probe hard_fault_probe.cpp)
target_link_libraries(hard_fault_probe PRIVATE wiper_warnings)
wiper_image(hard_fault_probe)
add_executable(assert_probe assert_probe.cpp)
target_link_libraries(assert_probe PRIVATE wiper_algo_core wiper_warnings)
wiper_image(assert_probe)
if(WIPER_BOARD MATCHES "^mps2-")
  # The CMSDK watchdog: the MPS2 boards only.
  add_executable(watchdog_report_probe watchdog_report_probe.cpp)
  target_include_directories(watchdog_report_probe PRIVATE ${PROJECT_SOURCE_DIR}/board/cmsdk)
  target_link_libraries(watchdog_report_probe PRIVATE wiper_algo_core wiper_warnings)
  wiper_image(watchdog_report_probe)
endif()
add_executable(stack_overflow_probe stack_overflow_probe.cpp)
target_link_libraries(stack_overflow_probe PRIVATE wiper_hal wiper_warnings)
wiper_image(stack_overflow_probe)
add_executable(main_loop_stall_probe main_loop_stall_probe.cpp)
target_include_directories(main_loop_stall_probe PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(main_loop_stall_probe PRIVATE wiper_hal wiper_warnings)
wiper_image(main_loop_stall_probe)
# On a board QEMU cannot run, the probes are built (and budget-checked) but not run.
if(WIPER_RUN_IN_QEMU)
  wiper_add_expect_test(platform.harness_reports_failures
    COMMAND ${qemu} -serial none -kernel $<TARGET_FILE:harness_failure_probe>
    EXIT 3
    OUTPUT "ok   Probe.Passes" "FAIL Probe.FailingCheck\n[^\n]*CHECK\\(two == 3\\) failed"
           "LONGS_EQUAL\\(2, 3\\)\n +expected <2> but was <3>" "FAIL Probe.FailingDoubles"
           "\n1 passed, 3 failed\n")
  wiper_add_expect_test(platform.hard_fault_is_reported
    COMMAND ${qemu} -serial none -kernel $<TARGET_FILE:hard_fault_probe>
    EXIT 101
    OUTPUT "\\*\\*\\* HardFault" "CFSR  = 0x00010000"  # UFSR.UNDEFINSTR
           "HFSR  = 0x40000000"  # FORCED: escalated from UsageFault
           "PC    = 0x[0-9a-f]+")
  wiper_add_expect_test(platform.assertion_is_reported
    COMMAND ${qemu} -serial none -kernel $<TARGET_FILE:assert_probe>
    EXIT 100 OUTPUT "assertion failed: two == 3" "assert_probe.cpp:[0-9]+")
  # Issue 21: a fatal report longer than the watchdog's timeout arrives whole (the console
  # feeds the watchdog while it drains), on the emulated core's exact time.
  wiper_add_expect_test(board.fatal_report_outlasts_the_watchdog
    COMMAND ${qemu} -icount shift=0 -serial none -kernel $<TARGET_FILE:watchdog_report_probe>
    EXIT 100 OUTPUT "assertion failed: report line 01 of 48"
                    "report line 48 of 48: the watchdog must not cut this report short\n"
                    "watchdog_report_probe.cpp:[0-9]+")
  set_tests_properties(board.fatal_report_outlasts_the_watchdog PROPERTIES LABELS board)
  # Issue 21: the MPU's guard turns a stack overflow into a reported fault, not a lock-up.
  wiper_add_expect_test(board.stack_overflow_is_reported
    COMMAND ${qemu} -serial none -kernel $<TARGET_FILE:stack_overflow_probe>
    EXIT 101
    OUTPUT "descending into a [0-9]+-byte stack with a 512-byte guard"
           # MMFSR: MMARVALID, MSTKERR (the frame's push hit the guard too), DACCVIOL
           "\\*\\*\\* HardFault" "CFSR  = 0x00000092"
           "HFSR  = 0x40000000"  # FORCED: escalated from MemManage
           "MMFAR = 0x20000[23][0-9a-f][0-9a-f]" "no exception frame" "the stack has overflowed")
  set_tests_properties(board.stack_overflow_is_reported PROPERTIES LABELS board)
  # Issue 21: the watchdog needs the main loop alive too; a stalled one ends in its interrupt.
  # sleep=off: the waits in WFI cost no host time.
  wiper_add_expect_test(board.main_loop_stall_ends_in_the_watchdog
    COMMAND ${qemu} -icount shift=0,sleep=off -serial none
            -kernel $<TARGET_FILE:main_loop_stall_probe>
    EXIT 103 OUTPUT "main loop alive for 2000 ticks, now stalled\n+\\*\\*\\* unexpected exception 2\n")
  set_tests_properties(board.main_loop_stall_ends_in_the_watchdog PROPERTIES LABELS board)
endif()

# The no-heap gate must refuse an image that allocates. EXCLUDE_FROM_ALL: only this test
# builds it, and the build is expected to fail at link time.
add_executable(heap_probe EXCLUDE_FROM_ALL heap_probe.cpp)
target_link_libraries(heap_probe PRIVATE wiper_warnings)
wiper_image(heap_probe NO_BUDGET)
wiper_add_expect_test(platform.no_heap_gate_refuses_allocation
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target heap_probe
  EXIT nonzero
  OUTPUT "undefined reference to `__wrap_malloc'" "undefined reference to `__wrap__Znwj'")
set_tests_properties(platform.no_heap_gate_refuses_allocation PROPERTIES RUN_SERIAL TRUE)

# Budgets (board/budgets.json): flash and RAM of every image, forbidden symbols, stack frames.
find_program(WIPER_PYTHON python3 REQUIRED)
set(budget_script ${PROJECT_SOURCE_DIR}/scripts/check_budgets.py)
set(budget_file ${PROJECT_SOURCE_DIR}/board/budgets.json)
get_property(images GLOBAL PROPERTY WIPER_IMAGES)
foreach(image IN LISTS images)
  add_test(NAME budget.${image}
    COMMAND ${WIPER_PYTHON} ${budget_script} image --budgets ${budget_file} --board ${WIPER_BOARD}
            --elf $<TARGET_FILE:${image}> --size ${CMAKE_SIZE} --nm ${CMAKE_NM})
  set_tests_properties(budget.${image} PROPERTIES LABELS budget)
endforeach()
add_test(NAME budget.stack_frames
  COMMAND ${WIPER_PYTHON} ${budget_script} stack --budgets ${budget_file}
          --objects ${CMAKE_BINARY_DIR}/algo ${CMAKE_BINARY_DIR}/hal ${CMAKE_BINARY_DIR}/board
                    ${CMAKE_BINARY_DIR}/firmware)
set_tests_properties(budget.stack_frames PROPERTIES LABELS budget)
wiper_add_expect_test(platform.budget_check_refuses_overrun
  COMMAND ${WIPER_PYTHON} ${budget_script} image --budgets ${CMAKE_CURRENT_SOURCE_DIR}/tiny_budgets.json
          --board ${WIPER_BOARD} --elf $<TARGET_FILE:wiper-firmware> --size ${CMAKE_SIZE} --nm ${CMAKE_NM}
  EXIT 1 OUTPUT "flash [0-9]+ of 1024 bytes [^\n]*OVER BUDGET" "ram [0-9]+ of 1024 bytes [^\n]*OVER BUDGET")
wiper_add_expect_test(platform.stack_check_refuses_large_frames
  COMMAND ${WIPER_PYTHON} ${budget_script} stack --budgets ${CMAKE_CURRENT_SOURCE_DIR}/tiny_budgets.json
          --objects ${CMAKE_BINARY_DIR}/firmware
  EXIT 1 OUTPUT "OVER BUDGET: [^\n]*check_linear_algebra")
