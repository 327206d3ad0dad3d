# The host (Linux/POSIX): the same board interface for native runs of the firmware and for the
# unit tests. Console = stdout, tick = the monotonic clock, serial = an in-memory loopback;
# PtyTransport is the host's end of a pseudo-terminal (the bus over a real tty).
add_library(wiper_board STATIC
  ${CMAKE_CURRENT_LIST_DIR}/host_board.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pty_transport.cpp)
target_include_directories(wiper_board PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(wiper_board PUBLIC wiper_board_interface PRIVATE wiper_hal_mock wiper_warnings)
