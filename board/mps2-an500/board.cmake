# Arm MPS2 with the AN500 FPGA image: Cortex-M7 (double-precision FPU), emulated by QEMU.
set(WIPER_BOARD_CPU cortex-m7)
set(WIPER_QEMU_MACHINE mps2-an500)
set(WIPER_QEMU_CPU cortex-m7)
set(WIPER_BOARD_FPU double)
wiper_add_mps2_board(${CMAKE_CURRENT_LIST_DIR})
