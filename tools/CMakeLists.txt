# Host tools: the `wipe` command line and host benchmarks. They may use the standard library.
add_library(wiper_tool_support STATIC
  common/command_line.cpp
  common/csv_table.cpp
  common/host_assert.cpp)
target_include_directories(wiper_tool_support PUBLIC common)
target_link_libraries(wiper_tool_support PUBLIC wiper_algo PRIVATE wiper_warnings)

add_subdirectory(wipe)
add_subdirectory(bench)
