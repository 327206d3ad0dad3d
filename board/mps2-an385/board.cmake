# Arm MPS2 with the AN385 FPGA image: Cortex-M3 (no FPU), emulated by QEMU.
set(WIPER_BOARD_CPU cortex-m3)
set(WIPER_QEMU_MACHINE mps2-an385)
set(WIPER_QEMU_CPU cortex-m3)
set(WIPER_BOARD_FPU none)
wiper_add_mps2_board(${CMAKE_CURRENT_LIST_DIR})
