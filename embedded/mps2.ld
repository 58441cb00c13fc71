/* Linker script of the emulated images (QEMU mps2-an500: Cortex-M7, mps2-an386: Cortex-M4):
 * code and read-only data at 0x0 (the boards' SSRAM1, standing in for flash), data, bss,
 * heap arena and stack at 0x20000000.  .data is loaded in CODE and copied by the reset
 * handler (startup.c), as from flash.  The stack is the last FOP_STACK_SIZE bytes of RAM
 * that the image uses, so that `size` reports all of the RAM: .data + .bss (+ the heap
 * arena in .bss, heap.c) + the stack section. */
MEMORY
{
  CODE (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(fop_reset_handler)
FOP_STACK_SIZE = DEFINED(FOP_STACK_SIZE) ? FOP_STACK_SIZE : 0x4000;

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init)) KEEP(*(.fini))
    . = ALIGN(4);
    __preinit_array_start = .; KEEP(*(.preinit_array)) __preinit_array_end = .;
    __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) __init_array_end = .;
    __fini_array_start = .; KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array)) __fini_array_end = .;
    . = ALIGN(8);
  } > CODE
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > CODE
  . = ALIGN(8);
  __data_load = .;
  .data : AT(__data_load)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(8);
    __data_end = .;
  } > RAM
  .bss (NOLOAD) :
  {
    __bss_start = .;
    *(.bss .bss.*) *(COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM
  .stack (NOLOAD) :
  {
    __stack_limit = .;
    . += FOP_STACK_SIZE;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM
  end = .;
  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}
