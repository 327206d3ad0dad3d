# Hardware interfaces. Boards implement them; firmware and tests use them.
add_library(wiper_hal STATIC
  src/console_stream.cpp
  src/crc32c.cpp
  src/cobs.cpp
  src/frame.cpp
  src/link_state_machine.cpp
  src/board_link.cpp
  src/joint_bus.cpp
  src/cobs_frame_transport.cpp
  src/record_store.cpp)
target_include_directories(wiper_hal PUBLIC include)
target_link_libraries(wiper_hal PUBLIC wiper_algo_core PRIVATE wiper_warnings)

# Same-API doubles of the hal interfaces, for tests and host tools (never in a firmware image):
# byte and frame pipes, the chaos decorator, RAM flash, and the arm's side of the bus (the
# simulated joints over a plant). Their own include root keeps firmware from reaching them.
add_library(wiper_hal_mock INTERFACE)
target_include_directories(wiper_hal_mock INTERFACE mock/include)
target_link_libraries(wiper_hal_mock INTERFACE wiper_hal)
