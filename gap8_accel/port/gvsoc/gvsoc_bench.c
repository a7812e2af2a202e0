// GVSOC bench image: the model and input embedded by gvsoc_blobs.S run through the engine,
// layer by layer, every layer timed with the fabric controller's RI5CY performance counters.
// GVSOC_BENCH_CORES 0: the reference path on the fabric controller alone; 1..8: the tiled path,
// its tiles computed by that many cluster cores (nn_cluster_gvsoc.c). The console gets one line per
// layer and the output tensors in hex, which tools/gap8/gvsoc_bench.py turns into gvsoc.json and
// compares with the host engine:
//   layer <i> <op> <macs> <cycles> <instructions> <load stalls> <instruction misses>
//   total <macs> <cycles> <instructions>
//   tensor <box|score> <bytes> <hex>
//   done
// Exit status 0, or 1 with an "error ..." line.
#include <string.h>

#include "gvsoc_rt.h"
#include "nn/nn_cluster.h"
#include "nn/nn_engine.h"
#include "nn/nn_model.h"
#include "nn/nn_plan.h"

extern const uint8_t gvsoc_model[];
extern const uint32_t gvsoc_model_size;
extern const uint8_t gvsoc_input[];
extern const uint32_t gvsoc_input_size;
extern uint8_t __l2_free_start[];
extern uint8_t __l2_end[];

#ifndef GVSOC_BENCH_CORES
#define GVSOC_BENCH_CORES 0
#endif

static nn_model_t model;
static nn_plan_t plan;
static nn_engine_t engine;
static char msg[160];
static int setup_status;
// The set-up (nn_plan_make: about 14.5 KB of stack) runs on this L2 stack; the layers run on
// the FC TCDM stack.
static _Alignas(16) uint8_t setup_stack[24576];

int main(void);

static int fail(const char *what, const char *detail) {
  gvsoc_puts("error ");
  gvsoc_puts(what);
  gvsoc_puts(": ");
  gvsoc_puts(detail);
  gvsoc_puts("\n");
  return 1;
}

static int setup(void) {
  if (nn_model_load(&model, gvsoc_model, gvsoc_model_size, msg, sizeof(msg)) != SCOUT_OK) {
    return fail("model", msg);
  }
  if (nn_plan_make(&plan, &model, 0, 0, msg, sizeof(msg)) != SCOUT_OK) {
    return fail("plan", msg);
  }
  size_t need = nn_engine_arena_size(&model, &plan);
  size_t have = (size_t)(__l2_end - __l2_free_start);
  if (need == 0 || need > have) {
    return fail("arena", "the model's arena does not fit the L2 left after the image");
  }
  nn_engine_options_t opt = nn_engine_options_default();
  opt.fuse = 0;  // layer by layer, so that every layer has its own counters
  if (GVSOC_BENCH_CORES > 0) {
    opt.path = NN_PATH_TILED;
    if (nn_cluster_open(GVSOC_BENCH_CORES) != SCOUT_OK) {
      return fail("cluster", "cannot open the cluster");
    }
  }
  if (nn_engine_init(&engine, &model, &plan, &opt, __l2_free_start, have, msg, sizeof(msg)) !=
      SCOUT_OK) {
    return fail("engine", msg);
  }
  const nn_model_tensor_t *in = &model.tensors[model.header->input_tensor];
  if (gvsoc_input_size != nn_model_tensor_bytes(in)) {
    return fail("input", "the embedded input is not the size of the model's input tensor");
  }
  memcpy(nn_engine_input(&engine), gvsoc_input, gvsoc_input_size);
  return 0;
}

static void put_fields(const uint64_t *v, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    gvsoc_puts(" ");
    gvsoc_put_u64(v[i]);
  }
  gvsoc_puts("\n");
}

static int run_layers(void) {
  uint64_t total[3] = {0, 0, 0};
  gvsoc_perf_start();
  for (uint32_t li = 0; li < model.header->num_layers; ++li) {
    const nn_model_layer_t *l = &model.layers[li];
    gvsoc_perf_t a, b;
    gvsoc_perf_read(&a);
    scout_status_t st = nn_engine_run_layer(&engine, li);
    gvsoc_perf_read(&b);
    if (st != SCOUT_OK) {
      return fail("run", scout_status_name(st));
    }
    uint64_t f[6] = {nn_model_layer_macs(&model, l), b.cycles - a.cycles,   b.insns - a.insns,
                     b.ld_stalls - a.ld_stalls,      b.imisses - a.imisses, 0};
    gvsoc_puts("layer ");
    gvsoc_put_u64(li);
    gvsoc_puts(" ");
    gvsoc_puts(nn_model_op_name(l->op));
    put_fields(f, 5);
    total[0] += f[0];
    total[1] += f[1];
    total[2] += f[2];
  }
  gvsoc_puts("cores ");
  gvsoc_put_u64(GVSOC_BENCH_CORES);
  gvsoc_puts("\ntotal");
  put_fields(total, 3);
  return 0;
}

static void put_tensor(const char *name, uint16_t id) {
  uint32_t n = nn_model_tensor_bytes(&model.tensors[id]);
  gvsoc_puts("tensor ");
  gvsoc_puts(name);
  gvsoc_puts(" ");
  gvsoc_put_u64(n);
  gvsoc_puts(" ");
  gvsoc_put_hex((const uint8_t *)nn_engine_tensor(&engine, id), n);
  gvsoc_puts("\n");
}

static void setup_entry(void *arg) {
  (void)arg;
  setup_status = setup();
}

int main(void) {
  gvsoc_call_on_stack(setup_entry, NULL, setup_stack + sizeof(setup_stack));
  if (setup_status != 0 || run_layers() != 0) {
    return 1;
  }
  put_tensor("box", model.header->box_tensor);
  put_tensor("score", model.header->score_tensor);
  gvsoc_puts("done\n");
  return 0;
}
