# The bench self-test image (scripts/bench-check): the stm32h743 only, built by the h7 preset
# with the firmware and held to the test images' budgets.
add_executable(bench_check bench_check.cpp)
target_include_directories(bench_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_CURRENT_SOURCE_DIR}/../../cortex-m)
target_link_libraries(bench_check PRIVATE wiper_hal wiper_warnings)
wiper_image(bench_check)
