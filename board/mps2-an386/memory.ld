/* QEMU mps2-an386 (hw/arm/mps2.c): ZBT SSRAM1 at 0x00000000 serves as flash (4 MiB), ZBT SSRAM2/3 at
 * 0x20000000 as RAM (4 MiB). Budgets in board/budgets.json keep images far smaller, to fit a
 * real controller MCU. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

WIPER_STACK_SIZE = 32K;

INCLUDE sections.ld
