/// @file nn_cluster.h
/// The compute cluster as the engine sees it, in the shape of the GAP8 PMSIS cluster API:
/// a team of cores forked on one function, a barrier, the core id, a shared L1 scratchpad and
/// asynchronous DMA between L2 and L1 (1-D or 2-D with a stride on the L2 side).
///
/// Ports (one is linked in):
/// - gap8_accel/port/host:      up to 8 pthreads started at open, spin-then-wait barriers,
///                              a 64 KB static L1 arena, memcpy DMA;
/// - gap8_accel/port/gap8:      pi_cl_team_fork, pi_cl_team_barrier, pi_core_id,
///                              pi_cl_l1_malloc, pi_cl_dma_cmd(_2d) / pi_cl_dma_cmd_wait;
/// - gap8_accel/port/baremetal: one core, a static L1 arena, memcpy DMA (RV32 test images).
#ifndef NN_CLUSTER_H
#define NN_CLUSTER_H

#include <stddef.h>
#include <stdint.h>

#include "scout/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Most cores a team can have (GAP8 cluster: 8).
#define NN_CLUSTER_MAX_CORES 8u

/// A DMA transfer in flight (storage for the port's command).
typedef struct nn_dma_cmd {
  uint32_t words[8];
} nn_dma_cmd_t;

/// Function run by every core of a team.
typedef void (*nn_cluster_fn_t)(void *arg);

/// Opens the cluster with `cores` cores (1 .. NN_CLUSTER_MAX_CORES; the baremetal port has 1
/// and clamps). Returns SCOUT_ERR_STATE if it is already open, SCOUT_ERR_ARG for 0 cores.
scout_status_t nn_cluster_open(uint32_t cores);

/// Closes the cluster (threads joined on the host).
void nn_cluster_close(void);

/// Cores of the open cluster (0 when closed).
uint32_t nn_cluster_cores(void);

/// Runs fn(arg) on every core of the team and returns when all have returned
/// (pi_cl_team_fork).
void nn_cluster_fork(nn_cluster_fn_t fn, void *arg);

/// Waits until every core of the team has arrived (pi_cl_team_barrier). Only inside a fork.
void nn_cluster_barrier(void);

/// Id of the calling core, 0 .. cores - 1 (pi_core_id); 0 outside a fork.
uint32_t nn_cluster_core_id(void);

/// The shared L1 scratchpad: its base (16-byte aligned) and size in bytes.
uint8_t *nn_cluster_l1(size_t *size);

/// Starts a copy L2 -> L1 (`to_l1` = 1) or L1 -> L2 (0) of `lines` lines of `line_bytes`
/// bytes; on the L2 side consecutive lines are `l2_stride` bytes apart, on the L1 side they
/// are packed. Completes at nn_cluster_dma_wait (the memcpy ports complete at once).
void nn_cluster_dma(void *l2, uint8_t *l1, uint32_t line_bytes, uint32_t lines, uint32_t l2_stride,
                    int to_l1, nn_dma_cmd_t *cmd);

/// Waits for a transfer started by nn_cluster_dma.
void nn_cluster_dma_wait(nn_dma_cmd_t *cmd);

#ifdef __cplusplus
}
#endif
#endif
