/* Start-up of the bare-metal GVSOC images (GAP8 fabric controller): the boot ROM loads the
 * image from the flash and jumps to _start. Stack at the top of the FC TCDM (gvsoc.ld), .bss
 * cleared, the FC instruction cache on, traps reported on the console, main's status written as
 * the simulation's exit code. */
#include "gvsoc_regs.h"
  .section .vectors, "ax"
  .option push
  .option norvc
  .global __gvsoc_vectors
__gvsoc_vectors:
  .rept 32
  j __gvsoc_trap_entry
  .endr
  j _start              /* 0x80: reset */
  j __gvsoc_trap_entry  /* 0x84: illegal instruction */
  j __gvsoc_trap_entry  /* 0x88: ecall */
  .option pop

  .section .text.start, "ax"
  .global _start
_start:
  .option push
  .option norelax
  la gp, __global_pointer$
  .option pop
  la sp, __gvsoc_stack_top
  la t0, __gvsoc_trap_entry
  csrw mtvec, t0
  la t0, __bss_start
  la t1, __bss_end
1:
  bgeu t0, t1, 2f
  sw zero, 0(t0)
  addi t0, t0, 4
  j 1b
2:
  li t0, GVSOC_FC_ICACHE_EN
  li t1, -1
  sw t1, 0(t0)
  call main
  call gvsoc_exit
3:
  j 3b

  .align 2
__gvsoc_trap_entry:
  la sp, __gvsoc_stack_top
  csrr a0, mcause
  csrr a1, mepc
  call gvsoc_trap
4:
  j 4b

/* void gvsoc_call_on_stack(void (*fn)(void *), void *arg, void *stack_top): runs fn(arg) on
 * another stack (in L2, for the set-up calls whose frames do not fit the FC TCDM). */
  .section .text.gvsoc_call_on_stack, "ax"
  .global gvsoc_call_on_stack
gvsoc_call_on_stack:
  mv t0, sp
  andi sp, a2, -16
  addi sp, sp, -16
  sw ra, 12(sp)
  sw t0, 8(sp)
  mv t1, a0
  mv a0, a1
  jalr t1
  lw ra, 12(sp)
  lw t0, 8(sp)
  mv sp, t0
  ret
