/* Section layout shared by the Cortex-M boards. The board's memory.ld defines the FLASH and RAM
 * regions and WIPER_STACK_SIZE, then INCLUDEs this file.
 *
 * RAM order is stack first, then .data and .bss: a stack overflow runs into the MPU's guard
 * below the stack and is reported as a HardFault, instead of silently overwriting statics. */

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

  /* WIPER_STACK_SIZE in all, lowest first: the fault stack, which the HardFault handler
   * switches to (board/cortex-m/faults.cpp); the guard, which the MPU makes no-access
   * (board/cortex-m/mpu.cpp), aligned to its size as the MPU wants; then the stack itself.
   * An overflow that skips part of the guard lands in the fault stack, still RAM, so the
   * HardFault's own entry still has somewhere to push its frame. */
  .stack (NOLOAD) : ALIGN(512)
  {
    __fault_stack_start = .;
    . += 512;
    __fault_stack_end = .;
    __stack_guard_start = .;
    . += 512;
    __stack_guard_end = .;
    __stack_start = .;
    . = __fault_stack_start + WIPER_STACK_SIZE;
    . = ALIGN(8);
    __stack_end = .;
  } > RAM
  ASSERT(__stack_end - __stack_start >= 1024, "WIPER_STACK_SIZE leaves no stack above its guard")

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
