# sim: the simulated robot cell, host only (double precision, the standard library), never
# linked into an image: the rigid-body arm and its table, the guiding hand, the bench loop (the
# board's link wired to the simulated joints), the person at the bench and the simulated cell,
# which runs the board's own control loop (algo/control/control_loop.hpp) against the arm.
add_library(wiper_sim STATIC
  src/bench_person.cpp)
target_include_directories(wiper_sim PUBLIC include)
target_link_libraries(wiper_sim PUBLIC wiper_algo_control wiper_hal_mock PRIVATE wiper_warnings)
