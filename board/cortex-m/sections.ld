/* Section layout shared by the Cortex-M boards. The board's memory.ld defines the FLASH and RAM
 * regions and WIPER_STACK_SIZE, then INCLUDEs this file.
 *
 * RAM order is stack first, then .data and .bss: a stack overflow runs off the bottom of RAM
 * and faults, instead of silently overwriting statics. */

ENTRY(Reset_Handler)
EXTERN(wiper_vector_table)  /* pull the startup object out of the board archive */

SECTIONS
{
  .isr_vector : ALIGN(128)
  {
    KEEP(*(.isr_vector))    /* must be first: the core reads SP and PC from address 0 (VTOR) */
  } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init))
    KEEP(*(.fini))
  } > FLASH

  /* Kept even with -fno-exceptions: newlib 4.3+ and libgcc expect the index to exist. */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array*))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array*))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > FLASH

  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_start = .;
    . += WIPER_STACK_SIZE;
    . = ALIGN(8);
    __stack_end = .;
  } > RAM

  .data : ALIGN(4)
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH
  _sidata = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    _sbss = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  /* RAM that outlives a warm reset (board::retained_memory()): neither loaded nor zeroed. */
  .noinit (NOLOAD) : ALIGN(4)
  {
    *(.noinit .noinit.*)
    . = ALIGN(4);
  } > RAM

  /* No heap: nothing may allocate (see the --wrap gate in board/CMakeLists.txt). */
  end = .;
  _end = .;
}
