/* QEMU mps2-an385 (hw/arm/mps2.c): ZBT SSRAM1 at 0x00000000 serves as flash (4 MiB), ZBT SSRAM2/3 at
 * 0x20000000 as RAM (4 MiB). Budgets in board/budgets.json keep images far smaller, to fit a
 * real controller MCU. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M - 64K
  STORAGE (rw) : ORIGIN = 0x003F0000, LENGTH = 64K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* An image may set its own (the firmware: -Wl,--defsym=WIPER_STACK_SIZE=...). */
WIPER_STACK_SIZE = DEFINED(WIPER_STACK_SIZE) ? WIPER_STACK_SIZE : 32K;

/* QEMU has no flash controller: the board emulates NOR flash on SSRAM1's top 64 KiB
 * (board/mps2/emulated_flash.hpp), which no image loads into. */
__wiper_storage_start = ORIGIN(STORAGE);
__wiper_storage_end = ORIGIN(STORAGE) + LENGTH(STORAGE);

INCLUDE sections.ld
