// The engine's cluster (nn_cluster.h) on the GAP8 of GVSOC, without the SDK: the fabric
// controller powers the cluster up, points the 8 cores at gvsoc_cluster_crt.S and forks work to
// them through a mailbox in L1; the FC waits for the team to finish (join). The team's barrier
// is a per-core arrival count (the cores have no atomic instructions). L1 holds the cores'
// stacks, the mailbox and the engine's scratchpad. DMA is a copy by the calling core (the
// cluster DMA is not driven yet), complete at once.
#include <string.h>

#include "gvsoc_regs.h"
#include "gvsoc_rt.h"
#include "nn/nn_cluster.h"

#define L1_ARENA_BYTES 52736u

typedef struct mailbox {
  volatile uint32_t seq;  ///< incremented by the FC for each fork
  volatile uint32_t team;
  nn_cluster_fn_t volatile fn;
  void *volatile arg;
  volatile uint32_t done[NN_CLUSTER_MAX_CORES];    ///< seq of the last fork each core finished
  volatile uint32_t arrive[NN_CLUSTER_MAX_CORES];  ///< barriers each core has reached
} mailbox_t;

static mailbox_t mbox __attribute__((section(".l1.bss")));
static _Alignas(16) uint8_t l1_arena[L1_ARENA_BYTES] __attribute__((section(".l1.bss")));
static uint32_t barriers_passed[NN_CLUSTER_MAX_CORES] __attribute__((section(".l1.bss")));
static uint32_t team_cores;

extern const uint8_t __gvsoc_cl_boot[];
void gvsoc_cluster_loop(uint32_t core) __attribute__((noreturn));

static volatile uint32_t *reg32(uint32_t addr) {
  return (volatile uint32_t *)(uintptr_t)addr;
}

static int on_cluster(void) {
  return gvsoc_cluster_id() == 0u;
}

void gvsoc_cluster_loop(uint32_t core) {
  uint32_t seen = 0;
  for (;;) {
    while (mbox.seq == seen) {
    }
    seen = mbox.seq;
    if (core < mbox.team) {
      mbox.fn(mbox.arg);
    }
    mbox.done[core] = seen;
  }
}

scout_status_t nn_cluster_open(uint32_t cores) {
  if (team_cores != 0) {
    return SCOUT_ERR_STATE;
  }
  if (cores == 0) {
    return SCOUT_ERR_ARG;
  }
  team_cores = cores > NN_CLUSTER_MAX_CORES ? NN_CLUSTER_MAX_CORES : cores;
  memset((void *)&mbox, 0, sizeof(mbox));
  memset(barriers_passed, 0, sizeof(barriers_passed));
  *reg32(GVSOC_CLUSTER_CTRL) = GVSOC_CLUSTER_CTRL_ON;  // power on
  *reg32(GVSOC_CLUSTER_CTRL) = GVSOC_CLUSTER_CTRL_ON;  // release reset
  *reg32(GVSOC_CLUSTER_ICACHE_EN) = 0xFFFFFFFFu;
  for (uint32_t c = 0; c < NN_CLUSTER_MAX_CORES; ++c) {
    *reg32(GVSOC_CLUSTER_BOOT_ADDR0 + 4u * c) = (uint32_t)(uintptr_t)__gvsoc_cl_boot;
  }
  *reg32(GVSOC_CLUSTER_FETCH_EN) = (1u << NN_CLUSTER_MAX_CORES) - 1u;
  return SCOUT_OK;
}

void nn_cluster_close(void) {
  team_cores = 0;  // the cores stay parked in their loop
}

uint32_t nn_cluster_cores(void) {
  return team_cores;
}

void nn_cluster_fork(nn_cluster_fn_t fn, void *arg) {
  mbox.fn = fn;
  mbox.arg = arg;
  mbox.team = team_cores;
  uint32_t seq = mbox.seq + 1u;
  mbox.seq = seq;
  for (uint32_t c = 0; c < NN_CLUSTER_MAX_CORES; ++c) {
    while (mbox.done[c] != seq) {
    }
  }
}

void nn_cluster_barrier(void) {
  uint32_t core = gvsoc_core_id();
  uint32_t n = ++barriers_passed[core];
  mbox.arrive[core] = n;
  for (uint32_t c = 0; c < mbox.team; ++c) {
    while ((int32_t)(mbox.arrive[c] - n) < 0) {
    }
  }
}

uint32_t nn_cluster_core_id(void) {
  return on_cluster() ? gvsoc_core_id() : 0u;
}

uint8_t *nn_cluster_l1(size_t *size) {
  if (size) {
    *size = L1_ARENA_BYTES;
  }
  return l1_arena;
}

void nn_cluster_dma(void *l2, uint8_t *l1, uint32_t line_bytes, uint32_t lines, uint32_t l2_stride,
                    int to_l1, nn_dma_cmd_t *cmd) {
  uint8_t *ext = (uint8_t *)l2;
  for (uint32_t i = 0; i < lines; ++i) {
    uint8_t *e = ext + (size_t)i * l2_stride;
    uint8_t *l = l1 + (size_t)i * line_bytes;
    if (to_l1) {
      memcpy(l, e, line_bytes);
    } else {
      memcpy(e, l, line_bytes);
    }
  }
  if (cmd) {
    cmd->words[0] = 1u;
  }
}

void nn_cluster_dma_wait(nn_dma_cmd_t *cmd) {
  if (cmd) {
    cmd->words[0] = 0u;
  }
}
