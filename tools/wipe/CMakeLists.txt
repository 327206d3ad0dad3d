add_executable(wipe
  main.cpp
  learn_command.cpp
  plan_command.cpp
  frame_command.cpp
  sim_command.cpp
  swept_coverage.cpp)
target_link_libraries(wipe PRIVATE wiper_algo wiper_hal wiper_tool_support nlohmann_json::nlohmann_json
  wiper_warnings)
set_target_properties(wipe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
