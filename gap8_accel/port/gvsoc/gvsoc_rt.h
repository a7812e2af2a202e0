/// @file gvsoc_rt.h
/// The few run-time services of the bare-metal GVSOC images: console, exit code and the RI5CY
/// performance counters (one set per core).
#ifndef GVSOC_RT_H
#define GVSOC_RT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Counter values read together.
typedef struct gvsoc_perf {
  uint32_t cycles;
  uint32_t insns;
  uint32_t ld_stalls;
  uint32_t imisses;
} gvsoc_perf_t;

/// Writes `n` bytes to the simulator's console (stdout peripheral of the calling core).
void gvsoc_write(const char *s, size_t n);
/// Writes a NUL-terminated string.
void gvsoc_puts(const char *s);
/// Writes `v` in decimal.
void gvsoc_put_u64(uint64_t v);
/// Writes `n` bytes as lower-case hexadecimal, no separators.
void gvsoc_put_hex(const uint8_t *p, size_t n);
/// Ends the simulation with exit status `code` (0..0x7FFFFFFF).
void gvsoc_exit(int code) __attribute__((noreturn));
/// Trap handler (called by crt0 with mcause and mepc): prints both, exits with status 3.
void gvsoc_trap(uint32_t mcause, uint32_t mepc) __attribute__((noreturn));

/// Resets the cycle, instruction, load-stall and instruction-miss counters and starts them.
void gvsoc_perf_start(void);
/// Reads the counters (they keep counting).
void gvsoc_perf_read(gvsoc_perf_t *p);

/// Runs fn(arg) with its stack pointer at `stack_top` (crt0.S): for calls whose frames do not
/// fit the FC TCDM stack (nn_plan_make takes about 14.5 KB).
void gvsoc_call_on_stack(void (*fn)(void *), void *arg, void *stack_top);

/// Hart id of the calling core: cluster (31 for the fabric controller) and core.
uint32_t gvsoc_cluster_id(void);
uint32_t gvsoc_core_id(void);

#ifdef __cplusplus
}
#endif
#endif
