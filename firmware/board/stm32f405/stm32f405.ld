/* STM32F405RG: 1 MB flash at 0x08000000, 128 KB SRAM at 0x20000000 (+ 64 KB CCM, unused).
 * There is NO heap: no `end`/`_end` symbol and no _sbrk, so linking anything that calls malloc
 * fails (newlib's malloc needs _sbrk_r -> _sbrk). All loop memory is static (.data/.bss). */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  SRAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

/* Main stack (MSP) at the top of SRAM; size reserved so that overflowing static data fails. */
_stack_size = 8K;
_estack = ORIGIN(SRAM) + LENGTH(SRAM);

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
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  /* Exception index tables would come from unwinding code: there must be none. */
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  _sidata = LOADADDR(.data);
  .data : ALIGN(4)
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > SRAM AT > FLASH

  .bss (NOLOAD) : ALIGN(4)
  {
    _sbss = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > SRAM

  /* Stack guard: static data plus the stack must fit in SRAM. */
  ASSERT(_ebss + _stack_size <= _estack, "static RAM + stack exceed SRAM")

}
