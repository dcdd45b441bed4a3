/* Test images for QEMU's MPS2 AN500 (Cortex-M7): code and constants (the model blob among them) in
 * ZBT SSRAM1 at 0x0 standing in for flash, data, bss and the stack in ZBT SSRAM2&3 at 0x20000000
 * standing in for the MCU's SRAM. QEMU loads the ELF's segments where they are linked, so .data is
 * also copied from its load address by the start-up code, as on a board booting from flash. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* The main stack: 16 KiB, six times the deepest path measured from reset (2.6 KiB with the
 * golden image's start-up and init; the tick itself 1.8 KiB: scripts/size_report.py,
 * docs/performance.md). */
__stack_size = 16K;

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .data : ALIGN(8)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(8);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_limit = .;
    . += __stack_size;
    __stack_top = .;
  } > RAM

}
