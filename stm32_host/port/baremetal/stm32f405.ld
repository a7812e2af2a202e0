/* STM32F405RG (Crazyflie 2.1, QEMU netduinoplus2): 1 MB flash at 0x08000000, 128 KB SRAM at
 * 0x20000000 (the 64 KB CCM at 0x10000000 is not used). Stack at the top of SRAM, no heap. */
ENTRY(Reset_Handler)
MEMORY
{
  FLASH (rx) : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 128K
}
_estack = ORIGIN(RAM) + LENGTH(RAM);
_min_stack = 8K;
SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : { *(.text*) *(.rodata*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  _sidata = LOADADDR(.data);
  .data : { . = ALIGN(4); _sdata = .; *(.data*) . = ALIGN(4); _edata = .; } > RAM AT > FLASH
  .bss (NOLOAD) : { . = ALIGN(4); _sbss = .; *(.bss*) *(COMMON) . = ALIGN(4); _ebss = .; } > RAM
  /* The stack needs _min_stack bytes above .bss. */
  ASSERT(_ebss + _min_stack <= _estack, "no room for the stack above .bss")
  /DISCARD/ : { *(.ARM.attributes) }
}
