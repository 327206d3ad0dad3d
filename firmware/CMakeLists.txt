# The application that runs on a board: self-check, then teach → learn → plan → wipe driven by
# the bench's commands (docs/commands.md).
# The host build without its unit tests (scripts/test's host preset: host-sanitize builds and
# runs the host firmware and its tests) builds the firmware only when asked (scripts/run host).
set(firmware_build)
if(NOT CMAKE_CROSSCOMPILING AND NOT WIPER_UNIT_TESTS)
  set(firmware_build EXCLUDE_FROM_ALL)
endif()
add_library(wiper_firmware_app STATIC ${firmware_build}
  self_check.cpp
  stored_data.cpp
  stroke_library.cpp
  board_settings.cpp
  stroke_learner.cpp
  table_planner.cpp
  console_command.cpp
  wipe_progress.cpp
  boot_count.cpp
  records.cpp
  command_interpreter.cpp
  settings_commands.cpp
  stroke_commands.cpp
  plan_timing.cpp
  control_tick.cpp
  cell_reach.cpp
  application.cpp)
target_include_directories(wiper_firmware_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The bench's commands (a wipe's preparation included), learning once a teach, the plan's
# timing once a plan or a wipe, the settings, the stroke library, the records and the cell's
# reach on another frame once a command run in the main loop beside the tick, which they do not
# delay: their code is built for size (-Os: the learner 25.7 kB on the m4 against 37.4 kB at
# -O3, the period extraction's double arithmetic soft-float on the M4F's single-precision FPU).
# The tick, the deferred damping design and the planner stay at -O3.
if(CMAKE_CROSSCOMPILING)
  set_source_files_properties(command_interpreter.cpp stroke_learner.cpp plan_timing.cpp
                              settings_commands.cpp board_settings.cpp stroke_commands.cpp
                              stroke_library.cpp records.cpp cell_reach.cpp
                              PROPERTIES COMPILE_OPTIONS -Os)
endif()
target_link_libraries(wiper_firmware_app PUBLIC wiper_algo_planner wiper_algo_control wiper_hal wiper_board_interface
  PRIVATE wiper_warnings)

add_executable(wiper-firmware ${firmware_build} main.cpp)
target_compile_definitions(wiper-firmware PRIVATE WIPER_VERSION="${PROJECT_VERSION}")
target_link_libraries(wiper-firmware PRIVATE wiper_firmware_app wiper_warnings)
if(CMAKE_CROSSCOMPILING)
  # Measured high-water mark 10 KiB or less (the banner prints it); 16 KiB keeps RAM + stack
  # within the 100 KiB budget.
  target_link_options(wiper-firmware PRIVATE -Wl,--defsym=WIPER_STACK_SIZE=16384)
endif()
wiper_image(wiper-firmware)
