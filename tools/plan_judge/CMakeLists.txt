# plan_judge: the real-geometry check of a plan.json (tests and benchmarks use it).
add_executable(plan_judge plan_judge.cpp)
target_link_libraries(plan_judge PRIVATE wiper_tool_support wiper_warnings)
set_target_properties(plan_judge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
