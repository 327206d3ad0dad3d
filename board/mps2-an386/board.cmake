# Arm MPS2 with the AN386 FPGA image: Cortex-M4F (single-precision FPU), emulated by QEMU.
set(WIPER_BOARD_CPU cortex-m4f)
set(WIPER_QEMU_MACHINE mps2-an386)
set(WIPER_QEMU_CPU cortex-m4)
set(WIPER_BOARD_FPU single)
wiper_add_mps2_board(${CMAKE_CURRENT_LIST_DIR})
