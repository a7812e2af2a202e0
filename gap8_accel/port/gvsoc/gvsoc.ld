/* Bare-metal GVSOC images on the GAP8 of the ai_deck (memory map of gap_sdk
 * tools/ld/link.gap8_rev1.ld): code, data and .bss in L2; the FC stack in the FC TCDM (an L2
 * stack costs several times the cycles); the rest of L2 after the image is the engine's arena
 * (__l2_free_start .. __l2_end). Cluster L1 (NOLOAD, never loaded by the boot ROM): the cluster
 * cores' stacks (8 x GVSOC_CL_STACK of gvsoc_regs.h) and the .l1.bss of nn_cluster_gvsoc.c. */
OUTPUT_ARCH(riscv)
ENTRY(_start)
MEMORY
{
  L2      : ORIGIN = 0x1C000000, LENGTH = 0x00080000
  FC_TCDM : ORIGIN = 0x1B000004, LENGTH = 0x00003FFC
  L1      : ORIGIN = 0x10000004, LENGTH = 0x0000FFFC
}

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > L2
  .text : ALIGN(4) {
    *(.text.start)
    . = ALIGN(256);
    KEEP(*(.cl_boot))
    *(.text .text.*)
  } > L2
  .rodata : ALIGN(16) {
    *(.rodata .rodata.* .srodata .srodata.*)
  } > L2
  .data : ALIGN(16) {
    *(.data .data.*)
    __global_pointer$ = . + 0x800;
    *(.sdata .sdata.*)
  } > L2
  .bss (NOLOAD) : ALIGN(16) {
    __bss_start = .;
    *(.sbss .sbss.* .bss .bss.* COMMON)
    . = ALIGN(16);
    __bss_end = .;
  } > L2
  __l2_free_start = ALIGN(16);
  __l2_end = ORIGIN(L2) + LENGTH(L2);

  .fc_stack (NOLOAD) : ALIGN(16) {
    . = . + 0x3000;
    __gvsoc_stack_top = .;
  } > FC_TCDM
  .l1 (NOLOAD) : ALIGN(16) {
    __gvsoc_cl_stacks = .;
    . = . + 8 * 1536;
    *(.l1.bss .l1.bss.*)
  } > L1
  /DISCARD/ : { *(.comment) *(.riscv.attributes) }
}
