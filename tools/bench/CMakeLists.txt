# Host benchmarks that read recordings. Run by scripts/bench, never by ctest.
add_executable(fit_bench fit_bench.cpp)
target_link_libraries(fit_bench PRIVATE wiper_algo_primitives wiper_tool_support wiper_warnings)
add_executable(ordering_bench ordering_bench.cpp)
target_link_libraries(ordering_bench PRIVATE wiper_algo_planner wiper_tool_support wiper_warnings)
