# Included by tests/CMakeLists.txt (its paths are relative to tests/).
# Benchmarks: run by scripts/bench, never by ctest. Not in the sanitizer build; on the host and
# the main target (m4) they build with everything, so they keep compiling; on the other boards
# only when scripts/bench asks for them (CI time: the same sources again). control_bench (the
# whole control law once more, a minute of the m4's build, alone at its end) builds with
# everything on the host only.
set(bench_build)
set(bench_image)
if(CMAKE_CROSSCOMPILING AND NOT WIPER_BOARD STREQUAL "mps2-an386")
  set(bench_build EXCLUDE_FROM_ALL)
  set(bench_image NO_BUDGET)
endif()
# The benchmarks a performance gate runs on this board (tests/perf/gates.json) build with all.
foreach(gated generator:mps2-an385 planner:mps2-an500)
  string(REPLACE ":" ";" gated ${gated})
  list(GET gated 0 bench)
  list(GET gated 1 board)
  set(${bench}_build ${bench_build})
  set(${bench}_image ${bench_image})
  if(WIPER_BOARD STREQUAL board)
    set(${bench}_build)
    set(${bench}_image)
  endif()
endforeach()
add_executable(platform_bench ${bench_build} bench/platform_bench.cpp)
target_link_libraries(platform_bench PRIVATE wiper_hal wiper_warnings)
wiper_image(platform_bench ${bench_image})
add_executable(generator_bench ${generator_build} bench/generator_bench.cpp)
target_link_libraries(generator_bench PRIVATE wiper_algo_primitives wiper_hal wiper_warnings)
target_include_directories(generator_bench PRIVATE support)
if(NOT CMAKE_CROSSCOMPILING)
  target_sources(generator_bench PRIVATE bench/allocation_counter.cpp)
  target_compile_definitions(generator_bench PRIVATE WIPER_HOST_BENCH)
  target_link_options(generator_bench PRIVATE
    LINKER:--wrap=malloc LINKER:--wrap=calloc LINKER:--wrap=realloc)
endif()
wiper_image(generator_bench ${generator_image})

add_executable(planner_bench ${planner_build} bench/planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE wiper_algo_planner wiper_hal wiper_warnings)
target_include_directories(planner_bench PRIVATE support)
wiper_image(planner_bench ${planner_image})

set(control_bench_build ${bench_build})
set(control_bench_image ${bench_image})
if(CMAKE_CROSSCOMPILING)
  set(control_bench_build EXCLUDE_FROM_ALL)
  set(control_bench_image NO_BUDGET)
endif()
add_executable(control_bench ${control_bench_build} bench/control_bench.cpp)
target_link_libraries(control_bench PRIVATE wiper_algo_control wiper_hal_mock wiper_warnings)
target_include_directories(control_bench PRIVATE support)
wiper_image(control_bench ${control_bench_image})

add_executable(bus_bench ${bench_build} bench/bus_bench.cpp)
target_link_libraries(bus_bench PRIVATE wiper_hal_mock wiper_warnings)
target_include_directories(bus_bench PRIVATE support)
wiper_image(bus_bench ${bench_image})

# Performance gates (label perf): instruction counts under -icount shift=0 against the budgets
# of tests/perf/gates.json for this board.
if(WIPER_RUN_IN_QEMU)
  set(perf_gates ${CMAKE_CURRENT_SOURCE_DIR}/perf/gates.json)
  file(READ ${perf_gates} perf_gates_text)
  foreach(bench generator_bench bus_bench planner_bench)
    string(JSON gated ERROR_VARIABLE no_gate GET "${perf_gates_text}" ${WIPER_BOARD} ${bench})
    if(NOT no_gate)
      add_test(NAME perf.${bench}
        COMMAND ${WIPER_HOST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/perf/perf_gate.py ${perf_gates}
                ${WIPER_BOARD} $<TARGET_FILE:${bench}> ${WIPER_QEMU} ${WIPER_QEMU_ARGS})
      set_tests_properties(perf.${bench} PROPERTIES LABELS perf TIMEOUT 1500)
    endif()
  endforeach()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${perf_gates})
endif()
