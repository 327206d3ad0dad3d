# arm_sim: the simulated joints on a pseudo-terminal, the peer of firmware in QEMU.
add_executable(arm_sim arm_sim.cpp bench_script.cpp bus_chaos.cpp simulation_link_end.cpp)
target_link_libraries(arm_sim PRIVATE wiper_sim wiper_board wiper_tool_support wiper_warnings)
set_target_properties(arm_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
