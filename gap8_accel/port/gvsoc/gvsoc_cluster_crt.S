/* Entry of the GAP8 cluster cores on GVSOC: a core starts at its boot address rounded down to
 * 256 bytes, plus 0x80 (checked on GVSOC, docs/gvsoc.md). Each core takes its stack in L1
 * (gvsoc.ld: __gvsoc_cl_stacks, GVSOC_CL_STACK bytes per core) and enters gvsoc_cluster_loop
 * with its core id. */
#include "gvsoc_regs.h"
  .section .cl_boot, "ax"
  .option push
  .option norvc
  .balign 256
  .global __gvsoc_cl_boot
__gvsoc_cl_boot:
  .rept 32
  j __gvsoc_cl_park
  .endr
  j __gvsoc_cl_start    /* 0x80 */
  j __gvsoc_cl_park
  j __gvsoc_cl_park
  .option pop
__gvsoc_cl_start:
  .option push
  .option norelax
  la gp, __global_pointer$
  .option pop
  csrr a0, mhartid
  andi a0, a0, 0x1f
  addi t0, a0, 1
  li t1, GVSOC_CL_STACK
  mul t0, t0, t1
  la sp, __gvsoc_cl_stacks
  add sp, sp, t0
  call gvsoc_cluster_loop
__gvsoc_cl_park:
  j __gvsoc_cl_park
