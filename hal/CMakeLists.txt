# Hardware interfaces. Boards implement them; firmware and tests use them.
add_library(wiper_hal STATIC
  src/console_stream.cpp
  src/crc32c.cpp
  src/cobs.cpp
  src/frame.cpp
  src/link_state_machine.cpp
  src/joint_bus.cpp
  src/cobs_frame_transport.cpp
  src/record_store.cpp)
target_include_directories(wiper_hal PUBLIC include)
target_link_libraries(wiper_hal PUBLIC wiper_algo_core PRIVATE wiper_warnings)
