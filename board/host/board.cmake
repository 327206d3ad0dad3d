# The host (Linux/POSIX): the same board interface for native runs of the firmware and for the
# unit tests. Console = stdout, tick = the monotonic clock, serial = an in-memory loopback.
add_library(wiper_board STATIC
  ${CMAKE_CURRENT_LIST_DIR}/host_board.cpp)
target_link_libraries(wiper_board PUBLIC wiper_board_interface PRIVATE wiper_warnings)
