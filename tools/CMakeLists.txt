# Host tools: the `wipe` command line and host benchmarks. They may use the standard library.
find_package(nlohmann_json 3.10 REQUIRED)

add_library(wiper_tool_support STATIC
  common/command_line.cpp
  common/csv_table.cpp
  common/output_file.cpp
  common/json_input.cpp
  common/swept_coverage.cpp
  common/quote_input.cpp
  common/host_assert.cpp)
target_include_directories(wiper_tool_support PUBLIC common)
target_link_libraries(wiper_tool_support PUBLIC wiper_algo_geometry nlohmann_json::nlohmann_json
  PRIVATE wiper_hal wiper_warnings)

add_subdirectory(wipe)
add_subdirectory(plan_judge)
add_subdirectory(arm_sim)
add_subdirectory(bench)
