# STM32H743ZI (e.g. NUCLEO-H743ZI2): Cortex-M7 at 480 MHz with the double-precision FPU, the
# real controller board. No QEMU machine (WIPER_QEMU_MACHINE stays unset): ctest builds every
# image for it and checks their budgets, but runs none. scripts/flash puts an image on a board.
set(WIPER_BOARD_CPU cortex-m7)
set(WIPER_BOARD_FPU double)
if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "${WIPER_BOARD} is a Cortex-M board: configure with the h7 preset")
endif()
if(NOT WIPER_CPU STREQUAL WIPER_BOARD_CPU)
  message(FATAL_ERROR "Board ${WIPER_BOARD} has a ${WIPER_BOARD_CPU}, but WIPER_CPU is ${WIPER_CPU}")
endif()

set(h7 ${CMAKE_CURRENT_LIST_DIR})
set(cortex_m ${CMAKE_CURRENT_LIST_DIR}/../cortex-m)
# The Cortex-M pieces that fit hardware: fault reports, the runtime hooks, SysTick. Not the
# semihosting console or exit: without a debugger a semihosting call faults.
add_library(wiper_board STATIC
  ${h7}/startup.cpp
  ${h7}/clocks.cpp
  ${h7}/usart.cpp
  ${h7}/flash_bank2.cpp
  ${h7}/memory_protection.cpp
  ${h7}/stm32h743_board.cpp
  ${cortex_m}/faults.cpp
  ${cortex_m}/mpu.cpp
  ${cortex_m}/runtime.cpp
  ${cortex_m}/systick.cpp
  ${cortex_m}/deferred.cpp)
target_include_directories(wiper_board PRIVATE ${h7} ${cortex_m})
target_link_libraries(wiper_board PUBLIC wiper_board_interface PRIVATE wiper_warnings)
# --enable-non-contiguous-regions: .bss that does not fit the DTCM spills into AXI SRAM
# (memory.ld).
target_link_options(wiper_board INTERFACE
  -T${h7}/memory.ld -L${cortex_m} LINKER:--enable-non-contiguous-regions)
set_property(TARGET wiper_board APPEND PROPERTY INTERFACE_LINK_DEPENDS
  ${h7}/memory.ld ${cortex_m}/sections.ld)
