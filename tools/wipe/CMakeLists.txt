add_executable(wipe
  main.cpp
  learn_command.cpp
  plan_command.cpp
  frame_command.cpp
  sim_command.cpp
  demo_command.cpp
  oscillator_command.cpp
  arm_reach.cpp
  stroke_models.cpp)
target_link_libraries(wipe PRIVATE wiper_algo_planner wiper_sim wiper_tool_support
  nlohmann_json::nlohmann_json wiper_warnings)
set_target_properties(wipe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# `wipe demo` finds its shipped inputs and the figure script in the source tree.
set_source_files_properties(demo_command.cpp PROPERTIES
  COMPILE_DEFINITIONS WIPER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
