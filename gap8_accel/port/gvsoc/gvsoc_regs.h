/// @file gvsoc_regs.h
/// GAP8 (ai_deck, chip gap_rev1) addresses and CSRs used by the bare-metal GVSOC port. Our own
/// constants; their values come from GreenWaves' gap_sdk (release 4.22): the memory map of
/// tools/ld/link.gap8_rev1.ld, the SoC control and stdout peripherals of
/// gap8/rtos/pulp/archi_pulp/include/archi/chips/gap/memory_map.h, the cluster control unit of
/// archi/cluster_ctrl/cluster_ctrl_v2.h and the RI5CY performance counters of
/// archi/riscv/pcer_v1.h. Checked on GVSOC's ai_deck target (docs/gvsoc.md).
#ifndef GVSOC_REGS_H
#define GVSOC_REGS_H

#define GVSOC_L2_BASE 0x1C000000u
#define GVSOC_L2_BYTES 0x00080000u
#define GVSOC_FC_TCDM_BASE 0x1B000000u
#define GVSOC_FC_TCDM_BYTES 0x00004000u
#define GVSOC_L1_BASE 0x10000000u
#define GVSOC_L1_BYTES 0x00010000u

/// stdout peripheral: a byte written at + (cluster << 7) + (core << 3) is printed.
#define GVSOC_STDOUT_BASE 0x1A110000u
/// SoC control CORE_STATUS: writing (1 << 31) | code ends the simulation with `code`.
#define GVSOC_CORE_STATUS 0x1A1040A0u
#define GVSOC_CORE_STATUS_EOC (1u << 31)
/// SoC control cluster power / reset bits (write CLUSTER_ON twice: power on, release reset).
#define GVSOC_CLUSTER_CTRL 0x1A104070u
#define GVSOC_CLUSTER_CTRL_ON (1u << 3)

/// Fabric controller instruction cache control (FC peripherals 0x1B200000 + 0x1400): all ones
/// enables it (the SDK's start-up does so).
#define GVSOC_FC_ICACHE_EN 0x1B201400

/// Cluster control unit (in the cluster's peripheral space).
#define GVSOC_CLUSTER_FETCH_EN 0x10200008u
#define GVSOC_CLUSTER_BOOT_ADDR0 0x10200040u
#define GVSOC_CLUSTER_ICACHE_EN 0x10201400u

/// Stack bytes of each cluster core, in L1 (gvsoc.ld reserves 8 of them).
#define GVSOC_CL_STACK 1536

/// RI5CY performance counters (CSR numbers).
#define GVSOC_CSR_PCER 0x7A0
#define GVSOC_CSR_PCMR 0x7A1
#define GVSOC_CSR_PCCR_CYCLES 0x780
#define GVSOC_CSR_PCCR_INSNS 0x781
#define GVSOC_CSR_PCCR_LD_STALL 0x782
#define GVSOC_CSR_PCCR_IMISS 0x784
#define GVSOC_CSR_PCCR_ALL 0x79F
/// PCER event bits of the counters above; PCMR bit 0 enables counting.
#define GVSOC_PCER_CYCLES (1u << 0)
#define GVSOC_PCER_INSNS (1u << 1)
#define GVSOC_PCER_LD_STALL (1u << 2)
#define GVSOC_PCER_IMISS (1u << 4)
#define GVSOC_PCMR_ENABLE 1u

#endif
