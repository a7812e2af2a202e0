// Host cluster: a team of up to NN_CLUSTER_MAX_CORES pthreads started at open (core 0 is the
// caller), spin-then-wait barriers for fork / join / team sync, a static 64 KB L1 arena, memcpy
// DMA.
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdatomic.h>
#include <string.h>
#include <time.h>

#include "nn/nn_cluster.h"

#define L1_BYTES 65536u

// How long a core that arrives at a barrier first polls before it sleeps on the condition
// variable. The engine forks once per layer: between two layers (and across the load imbalance
// of one layer) the wait is a few microseconds, which a futex wake-up (5-50 us, more when the
// woken thread must be scheduled) would exceed; a core idle for longer (between inferences)
// stops spinning and sleeps.
#define SPIN_NS 60000

// A reusable barrier: the last of `n` arrivals resets the count and advances the generation;
// the others poll the generation for SPIN_NS, then sleep until it moves. The generation is
// advanced under the mutex and the sleepers re-check it under the mutex: no lost wake-up.
typedef struct spin_barrier {
  _Alignas(64) atomic_uint count;
  _Alignas(64) atomic_uint generation;
  uint32_t n;
  pthread_mutex_t lock;
  pthread_cond_t moved;
} spin_barrier_t;

static _Alignas(64) uint8_t l1_arena[L1_BYTES];
static uint32_t team_cores;
static spin_barrier_t team_barrier, start_barrier, end_barrier;
static pthread_t workers[NN_CLUSTER_MAX_CORES];
static nn_cluster_fn_t job_fn;
static void *job_arg;
static int quitting;
static _Thread_local uint32_t this_core;

static int64_t now_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}

static void cpu_relax(void) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

static int barrier_init(spin_barrier_t *b, uint32_t n) {
  atomic_init(&b->count, 0u);
  atomic_init(&b->generation, 0u);
  b->n = n;
  if (pthread_mutex_init(&b->lock, NULL) != 0) {
    return -1;
  }
  if (pthread_cond_init(&b->moved, NULL) != 0) {
    pthread_mutex_destroy(&b->lock);
    return -1;
  }
  return 0;
}

static void barrier_destroy(spin_barrier_t *b) {
  pthread_cond_destroy(&b->moved);
  pthread_mutex_destroy(&b->lock);
}

// 1 when the generation moved past g within SPIN_NS (checking the clock every 64 polls).
static int barrier_spin(spin_barrier_t *b, uint32_t g) {
  int64_t until = now_ns() + SPIN_NS;
  for (;;) {
    for (int k = 0; k < 64; ++k) {
      if (atomic_load_explicit(&b->generation, memory_order_acquire) != g) {
        return 1;
      }
      cpu_relax();
    }
    if (now_ns() > until) {
      return 0;
    }
  }
}

static void barrier_wait(spin_barrier_t *b) {
  uint32_t g = atomic_load_explicit(&b->generation, memory_order_acquire);
  if (atomic_fetch_add_explicit(&b->count, 1u, memory_order_acq_rel) + 1u == b->n) {
    atomic_store_explicit(&b->count, 0u, memory_order_relaxed);
    pthread_mutex_lock(&b->lock);
    atomic_store_explicit(&b->generation, g + 1u, memory_order_release);
    pthread_cond_broadcast(&b->moved);
    pthread_mutex_unlock(&b->lock);
    return;
  }
  if (barrier_spin(b, g)) {
    return;
  }
  pthread_mutex_lock(&b->lock);
  while (atomic_load_explicit(&b->generation, memory_order_acquire) == g) {
    pthread_cond_wait(&b->moved, &b->lock);
  }
  pthread_mutex_unlock(&b->lock);
}

// Workers live from open to close and wait on the start barrier for each fork, as the cluster
// cores wait for pi_cl_team_fork.
static void *worker_main(void *p) {
  this_core = (uint32_t)(uintptr_t)p;
  for (;;) {
    barrier_wait(&start_barrier);
    if (quitting) {
      return NULL;
    }
    job_fn(job_arg);
    barrier_wait(&end_barrier);
  }
}

scout_status_t nn_cluster_open(uint32_t cores) {
  if (team_cores != 0) {
    return SCOUT_ERR_STATE;
  }
  if (cores == 0 || cores > NN_CLUSTER_MAX_CORES) {
    return SCOUT_ERR_ARG;
  }
  if (barrier_init(&team_barrier, cores) != 0 || barrier_init(&start_barrier, cores) != 0 ||
      barrier_init(&end_barrier, cores) != 0) {
    return SCOUT_ERR_STATE;
  }
  quitting = 0;
  for (uint32_t c = 1; c < cores; ++c) {
    if (pthread_create(&workers[c], NULL, worker_main, (void *)(uintptr_t)c) != 0) {
      // Without all threads the barriers would never open: this is unrecoverable.
      __builtin_trap();
    }
  }
  team_cores = cores;
  this_core = 0;
  return SCOUT_OK;
}

void nn_cluster_close(void) {
  if (team_cores == 0) {
    return;
  }
  quitting = 1;
  barrier_wait(&start_barrier);
  for (uint32_t c = 1; c < team_cores; ++c) {
    pthread_join(workers[c], NULL);
  }
  barrier_destroy(&team_barrier);
  barrier_destroy(&start_barrier);
  barrier_destroy(&end_barrier);
  team_cores = 0;
}

uint32_t nn_cluster_cores(void) {
  return team_cores;
}

void nn_cluster_fork(nn_cluster_fn_t fn, void *arg) {
  if (team_cores <= 1) {
    this_core = 0;
    fn(arg);
    return;
  }
  job_fn = fn;
  job_arg = arg;
  barrier_wait(&start_barrier);
  fn(arg);
  barrier_wait(&end_barrier);
}

void nn_cluster_barrier(void) {
  if (team_cores > 1) {
    barrier_wait(&team_barrier);
  }
}

uint32_t nn_cluster_core_id(void) {
  return this_core;
}

uint8_t *nn_cluster_l1(size_t *size) {
  if (size) {
    *size = L1_BYTES;
  }
  return l1_arena;
}

void nn_cluster_dma(void *l2, uint8_t *l1, uint32_t line_bytes, uint32_t lines, uint32_t l2_stride,
                    int to_l1, nn_dma_cmd_t *cmd) {
  uint8_t *ext = (uint8_t *)l2;
  if (lines == 1u) {
    if (to_l1) {
      memcpy(l1, ext, line_bytes);
    } else {
      memcpy(ext, l1, line_bytes);
    }
  } else {
    for (uint32_t i = 0; i < lines; ++i) {
      if (to_l1) {
        memcpy(l1 + (size_t)i * line_bytes, ext + (size_t)i * l2_stride, line_bytes);
      } else {
        memcpy(ext + (size_t)i * l2_stride, l1 + (size_t)i * line_bytes, line_bytes);
      }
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
