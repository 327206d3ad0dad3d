# The application that runs on a board. For now: a banner and a power-on self-check.
add_library(wiper_firmware_app STATIC
  self_check.cpp
  stored_data.cpp
  stroke_learner.cpp
  table_planner.cpp
  console_command.cpp
  application.cpp)
target_include_directories(wiper_firmware_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wiper_firmware_app PUBLIC wiper_algo wiper_hal wiper_board_interface
  PRIVATE wiper_warnings)

add_executable(wiper-firmware main.cpp)
target_compile_definitions(wiper-firmware PRIVATE WIPER_VERSION="${PROJECT_VERSION}")
target_link_libraries(wiper-firmware PRIVATE wiper_firmware_app wiper_warnings)
wiper_image(wiper-firmware)
