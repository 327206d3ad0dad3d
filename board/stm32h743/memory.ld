/* STM32H743ZI (RM0433 memory map). Code runs from flash bank 1; bank 2 (0x08100000, 1 MiB) is
 * the application's storage (board::storage()) and not the linker's.
 *
 * The stack, .data and .bss live in the 128 KiB DTCM: zero wait states at the core clock, never
 * cached, nothing else on its bus, so the 1 kHz control loop's timing does not depend on cache
 * hits. The firmware's RAM budget (board/budgets.json) keeps all of it there. Images with more
 * statics than the DTCM holds (test images, the planner benchmark) spill whole .bss input
 * sections over into the 512 KiB AXI SRAM, through the D-cache: the board links with
 * --enable-non-contiguous-regions, so a section that does not fit .bss goes to .bss_axi. */
MEMORY
{
  FLASH    (rx)  : ORIGIN = 0x08000000, LENGTH = 1M
  RAM      (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
  AXI_SRAM (rwx) : ORIGIN = 0x24000000, LENGTH = 512K
}

/* An image may set its own (the firmware: -Wl,--defsym=WIPER_STACK_SIZE=...). */
WIPER_STACK_SIZE = DEFINED(WIPER_STACK_SIZE) ? WIPER_STACK_SIZE : 32K;

INCLUDE sections.ld

SECTIONS
{
  .bss_axi (NOLOAD) : ALIGN(4)
  {
    _sbss_axi = .;
    *(.bss .bss.*)
    . = ALIGN(4);
    _ebss_axi = .;
  } > AXI_SRAM
}
