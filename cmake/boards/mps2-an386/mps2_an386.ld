/* Linker script for QEMU's mps2-an386 (Cortex-M4 with FPU), read from QEMU's
 * `info mtree`: 4 MiB SSRAM1 at 0x00000000 used as flash (code, constants,
 * the initial values of .data) and 4 MiB SSRAM2/3 at 0x20000000 as RAM.
 * There is deliberately no heap: no `end` symbol and no heap section, so an
 * image that needs malloc (through newlib's _sbrk) fails to link.
 * To port: change the two MEMORY lines to the part's flash and SRAM. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Main stack at the top of RAM; the image's worst case is far below this,
 * the check only reserves it so that .bss cannot grow into it. */
__stack_size = 16K;
__stack_top = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
  .isr_vector : ALIGN(4)
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text : ALIGN(4)
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init))
    KEEP(*(.fini))
  } > FLASH

  /* Unwind tables: with -fno-exceptions only libgcc's helpers bring any. */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  /* Constructors of static objects, run by the start-up code before main. */
  .init_array : ALIGN(4)
  {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  /* Initialized data: lives in RAM, its initial values in flash. */
  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  ASSERT(__bss_end + __stack_size <= __stack_top, "RAM overflow: .data + .bss + stack exceed RAM")
}
