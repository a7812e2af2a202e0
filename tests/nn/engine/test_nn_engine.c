// Engine on the committed tiny SSD: the memory plan respects the GAP8 budgets and never
// overlaps live tensors; the reference path reproduces TFLite's BUILTIN_REF outputs byte for
// byte; the tiled path on the cluster (8 cores on the host, 1 on RV32), the reference path split
// over the cluster and the reference kernels give the same bytes for every layer;
// post-processing gives sorted, valid detections.
#include <string.h>

#include "nn/nn_cluster.h"
#include "nn/nn_engine.h"
#include "ssd_tiny_data.h"
#include "synthetic_data.h"
#include "unit.h"

static nn_model_t model;
static nn_plan_t plan, plan_small;
// Room for the activations and, on x86 hosts, the weights the fast kernels re-lay out.
static _Alignas(16) uint8_t arena[1024 * 1024];
static uint32_t layer_crc[NN_MAX_LAYERS];
static uint32_t mismatched_layers;
static char msg[256];

static void load(void) {
  UT_EQ(nn_model_load(&model, ssd_tiny_model, ssd_tiny_model_size, msg, sizeof(msg)), SCOUT_OK);
}

static void record_cb(void *user, uint32_t li, const int8_t *out, uint32_t bytes) {
  (void)user;
  layer_crc[li] = nn_model_crc32(0, out, bytes);
}

static void check_cb(void *user, uint32_t li, const int8_t *out, uint32_t bytes) {
  (void)user;
  if (layer_crc[li] != nn_model_crc32(0, out, bytes)) {
    if (mismatched_layers == 0) {
      ut_print("    first differing layer: ");
      ut_print_u64(li);
      ut_print("\n");
    }
    mismatched_layers++;
  }
}

static int parallel_reference;  // run the reference path on the open cluster
static int no_fuse;             // run every layer alone (nn_engine_options_t.fuse = 0)
static uint32_t cluster_cores = NN_CLUSTER_MAX_CORES;  // cores of the cluster run() opens
// nn_engine_options_t.parallel_min_work: 0 (the tests' default) shares every layer, small ones
// included, so that the tiny model's layers are split too.
static uint32_t min_work;

static int run(const nn_plan_t *p, nn_engine_kernels_t kernels, nn_engine_path_t path,
               nn_engine_layer_cb_t cb, nn_engine_t *e) {
  nn_engine_options_t o = nn_engine_options_default();
  o.kernels = kernels;
  o.path = path;
  o.fuse = !no_fuse;
  o.parallel_min_work = min_work;
  size_t need = nn_engine_arena_size(&model, p);
  if (!UT_CHECK(need > 0 && need <= sizeof(arena))) {
    return 0;
  }
  if (!UT_EQ(nn_engine_init(e, &model, p, &o, arena, sizeof(arena), msg, sizeof(msg)), SCOUT_OK)) {
    ut_print(msg);
    return 0;
  }
  if (model.base == synthetic_model) {
    memcpy(nn_engine_input(e), synthetic_input, synthetic_input_size);
  } else {
    memcpy(nn_engine_input(e), ssd_tiny_input, ssd_tiny_input_size);
  }
  nn_engine_set_callback(e, cb, NULL);
  int cluster = path == NN_PATH_TILED || parallel_reference;
  if (cluster) {
    UT_EQ(nn_cluster_open(cluster_cores), SCOUT_OK);
  }
  scout_status_t st = nn_engine_run(e);
  if (cluster) {
    nn_cluster_close();
  }
  return UT_EQ(st, SCOUT_OK);
}

static uint32_t count_diff(const int8_t *a, const unsigned char *b, size_t n) {
  uint32_t d = 0;
  for (size_t i = 0; i < n; ++i) {
    d += (uint8_t)a[i] != b[i];
  }
  return d;
}

static void test_plan_respects_budgets(void) {
  load();
  UT_EQ(nn_plan_make(&plan, &model, 0, 0, msg, sizeof(msg)), SCOUT_OK);
  UT_CHECK(plan.l2_peak_bytes <= NN_PLAN_L2_BUDGET);
  UT_CHECK(plan.l1_peak_bytes <= NN_PLAN_L1_BUDGET);
  UT_CHECK(plan.l1_peak_bytes > 0);
  UT_EQ(plan.l3_tensors, 0);  // the tiny model fits L2
  for (uint32_t li = 0; li < model.header->num_layers; ++li) {
    UT_CHECK(plan.layers[li].l1_bytes <= NN_PLAN_L1_BUDGET);
  }
  // No two tensors that are live in the same layer share bytes of the same region.
  int32_t first[NN_MAX_TENSORS], last[NN_MAX_TENSORS];
  const nn_model_header_t *h = model.header;
  for (uint32_t i = 0; i < h->num_tensors; ++i) {
    first[i] = -1;
    last[i] = -1;
  }
  first[h->input_tensor] = 0;
  for (uint32_t li = 0; li < h->num_layers; ++li) {
    const nn_model_layer_t *l = &model.layers[li];
    for (uint32_t k = 0; k < l->num_inputs; ++k) {
      last[nn_model_layer_input(&model, l, k)] = (int32_t)li;
    }
    first[l->output] = (int32_t)li;
    last[l->output] = last[l->output] < (int32_t)li ? (int32_t)li : last[l->output];
  }
  last[h->box_tensor] = last[h->score_tensor] = (int32_t)h->num_layers;
  uint32_t overlaps = 0;
  for (uint32_t a = 0; a < h->num_tensors; ++a) {
    for (uint32_t b = a + 1; b < h->num_tensors; ++b) {
      if (first[a] < 0 || first[b] < 0 || plan.tensors[a].region != plan.tensors[b].region ||
          first[a] > last[b] || first[b] > last[a]) {
        continue;
      }
      uint32_t a0 = plan.tensors[a].offset, a1 = a0 + nn_model_tensor_bytes(&model.tensors[a]);
      uint32_t b0 = plan.tensors[b].offset, b1 = b0 + nn_model_tensor_bytes(&model.tensors[b]);
      overlaps += (a0 < b1 && b0 < a1);
    }
  }
  UT_EQ(overlaps, 0);
  // A smaller L1 (16 KB) forces more tiles (row and channel splits).
  UT_EQ(nn_plan_make(&plan_small, &model, 0, 16384, msg, sizeof(msg)), SCOUT_OK);
  UT_CHECK(plan_small.total_tiles > plan.total_tiles);
  UT_CHECK(plan_small.l1_peak_bytes <= 16384u);
  // An impossible budget is refused with the layer named.
  UT_EQ(nn_plan_make(&plan_small, &model, 0, 256, msg, sizeof(msg)), SCOUT_ERR_NOSPACE);
  UT_EQ(memcmp(msg, "layer 0 (PAD): no tiling", 24), 0);
  UT_EQ(nn_plan_make(&plan_small, &model, 0, 16384, msg, sizeof(msg)), SCOUT_OK);
}

static void test_reference_matches_tflite(void) {
  nn_engine_t e;
  if (!run(&plan, NN_KERNELS_AUTO, NN_PATH_REFERENCE, record_cb, &e)) {
    return;
  }
  const nn_model_header_t *h = model.header;
  UT_EQ(count_diff(nn_engine_tensor(&e, h->box_tensor), ssd_tiny_boxes, ssd_tiny_boxes_size), 0);
  UT_EQ(count_diff(nn_engine_tensor(&e, h->score_tensor), ssd_tiny_scores, ssd_tiny_scores_size),
        0);
}

static void test_reference_kernels_match(void) {
  nn_engine_t e;
  mismatched_layers = 0;
  if (run(&plan, NN_KERNELS_REF, NN_PATH_REFERENCE, check_cb, &e)) {
    UT_EQ(mismatched_layers, 0);
  }
}

static void test_tiled_matches_reference(void) {
  nn_engine_t e;
  mismatched_layers = 0;
  if (run(&plan, NN_KERNELS_AUTO, NN_PATH_TILED, check_cb, &e)) {
    UT_EQ(mismatched_layers, 0);
    UT_EQ(count_diff(nn_engine_tensor(&e, model.header->score_tensor), ssd_tiny_scores,
                     ssd_tiny_scores_size),
          0);
  }
}

static void test_parallel_reference_matches(void) {
  nn_engine_t e;
  mismatched_layers = 0;
  parallel_reference = 1;
  if (run(&plan, NN_KERNELS_AUTO, NN_PATH_REFERENCE, check_cb, &e)) {
    UT_EQ(mismatched_layers, 0);
  }
  parallel_reference = 0;
}

// One thread and two or three (every layer shared, then only the layers above the default
// work threshold) give every layer the same bytes with the fast kernels, fused and unfused, on
// the tiny SSD and on the synthetic model (every op kind: PAD, DEPTHWISE, ADD, QUANTIZE,
// CONV 3x3 / 1x1, RESHAPE, CONCAT, LOGISTIC). Two cores split the tiny SSD's odd row counts
// by channels, three its even ones: both kinds of share are covered.
static void check_threads_on(const nn_plan_t *p) {
  static const uint32_t cores[2] = {2, 3};
  static const uint32_t thresholds[2] = {0, NN_ENGINE_PARALLEL_MIN_WORK};
  for (int f = 0; f < 2; ++f) {
    nn_engine_t e;
    no_fuse = f;
    parallel_reference = 0;
    if (!run(p, NN_KERNELS_AUTO, NN_PATH_REFERENCE, record_cb, &e)) {
      continue;
    }
    for (int c = 0; c < 2; ++c) {
      for (int t = 0; t < 2; ++t) {
        parallel_reference = 1;
        cluster_cores = cores[c];
        min_work = thresholds[t];
        mismatched_layers = 0;
        if (run(p, NN_KERNELS_AUTO, NN_PATH_REFERENCE, check_cb, &e)) {
          UT_EQ(mismatched_layers, 0);
        }
      }
    }
  }
  no_fuse = 0;
  parallel_reference = 0;
  cluster_cores = NN_CLUSTER_MAX_CORES;
  min_work = 0;
}

static void test_threads_give_the_same_bytes(void) {
  check_threads_on(&plan);
  static nn_model_t syn;
  static nn_plan_t p_syn;
  UT_EQ(nn_model_load(&syn, synthetic_model, synthetic_model_size, msg, sizeof(msg)), SCOUT_OK);
  UT_EQ(nn_plan_make(&p_syn, &syn, 0, 0, msg, sizeof(msg)), SCOUT_OK);
  nn_model_t saved = model;
  model = syn;
  check_threads_on(&p_syn);
  model = saved;
}

// A 1x1 CONV_2D and the ADD after it, run together a chunk of rows at a time, give every
// layer the bytes of the layer-by-layer run, on one core and split over the cluster, with both
// kernel selections; the tiny SSD's residual blocks are fused (and only on the reference path).
static void test_fused_matches_unfused(void) {
  static const nn_engine_kernels_t ks[2] = {NN_KERNELS_REF, NN_KERNELS_AUTO};
  for (int k = 0; k < 2; ++k) {
    for (int par = 0; par < 2; ++par) {
      nn_engine_t e;
      parallel_reference = par;
      no_fuse = 1;
      if (!run(&plan, ks[k], NN_PATH_REFERENCE, record_cb, &e)) {
        break;
      }
      uint32_t heads = 0;
      for (uint32_t li = 0; li < model.header->num_layers; ++li) {
        heads += nn_engine_layer_fusion(&e, li) != NN_FUSE_NONE;
      }
      UT_EQ(heads, 0);
      no_fuse = 0;
      mismatched_layers = 0;
      if (!run(&plan, ks[k], NN_PATH_REFERENCE, check_cb, &e)) {
        break;
      }
      UT_EQ(mismatched_layers, 0);
      for (uint32_t li = 0; li < model.header->num_layers; ++li) {
        int f = nn_engine_layer_fusion(&e, li);
        heads += f == NN_FUSE_HEAD;
        if (f == NN_FUSE_HEAD) {
          UT_EQ(model.layers[li].op, NN_OP_CONV_2D);
          UT_EQ(model.layers[li + 1u].op, NN_OP_ADD);
          UT_EQ(nn_engine_layer_fusion(&e, li + 1u), NN_FUSE_TAIL);
        }
      }
      UT_CHECK(heads >= 4);
    }
  }
  parallel_reference = 0;
  no_fuse = 0;
  nn_engine_t e;
  if (run(&plan, NN_KERNELS_AUTO, NN_PATH_TILED, NULL, &e)) {
    uint32_t fused = 0;
    for (uint32_t li = 0; li < model.header->num_layers; ++li) {
      fused += nn_engine_layer_fusion(&e, li) != NN_FUSE_NONE;
    }
    UT_EQ(fused, 0);
  }
}

static void test_small_tiles_match_reference(void) {
  nn_engine_t e;
  mismatched_layers = 0;
  if (run(&plan_small, NN_KERNELS_REF, NN_PATH_TILED, check_cb, &e)) {
    UT_EQ(mismatched_layers, 0);
    UT_EQ(count_diff(nn_engine_tensor(&e, model.header->box_tensor), ssd_tiny_boxes,
                     ssd_tiny_boxes_size),
          0);
  }
}

static void test_detections_are_sorted_and_valid(void) {
  nn_engine_t e;
  if (!run(&plan, NN_KERNELS_AUTO, NN_PATH_REFERENCE, NULL, &e)) {
    return;
  }
  nn_ssd_detection_t det[16];
  int32_t n = -1;
  UT_EQ(nn_engine_detect(&e, det, 16, &n), SCOUT_OK);
  UT_CHECK(n >= 1 && n <= model.ssd->max_detections);
  for (int32_t k = 0; k < n; ++k) {
    UT_CHECK(det[k].class_id >= 0 && det[k].class_id < model.ssd->num_classes);
    UT_CHECK(det[k].anchor >= 0 && det[k].anchor < (int32_t)model.ssd->num_anchors);
    UT_CHECK(det[k].box_q16[0] <= det[k].box_q16[2] && det[k].box_q16[1] <= det[k].box_q16[3]);
    if (k > 0) {
      UT_CHECK(det[k].score_q16 <= det[k - 1].score_q16);
    }
  }
}

static void test_engine_rejects_bad_setup(void) {
  nn_engine_t e;
  nn_engine_options_t o = nn_engine_options_default();
  size_t need = nn_engine_arena_size(&model, &plan);
  UT_EQ(nn_engine_init(&e, &model, &plan, &o, arena, need - 16u, msg, sizeof(msg)),
        SCOUT_ERR_NOSPACE);
  UT_EQ(memcmp(msg, "engine: arena of", 16), 0);
  UT_EQ(nn_engine_init(&e, &model, &plan, &o, arena + 4, need, msg, sizeof(msg)), SCOUT_ERR_ARG);
  UT_EQ(nn_engine_arena_size(NULL, &plan), 0u);
  o.path = NN_PATH_TILED;  // without an open cluster
  UT_EQ(nn_engine_init(&e, &model, &plan, &o, arena, sizeof(arena), msg, sizeof(msg)), SCOUT_OK);
  UT_EQ(nn_engine_run(&e), SCOUT_ERR_STATE);
  UT_EQ(nn_cluster_open(0), SCOUT_ERR_ARG);
  UT_EQ(nn_cluster_open(2), SCOUT_OK);
  UT_EQ(nn_cluster_open(2), SCOUT_ERR_STATE);
  nn_cluster_close();
}

// Every op of the format (PAD, DEPTHWISE, ADD, QUANTIZE, CONV 3x3 / 1x1, RESHAPE, CONCAT,
// LOGISTIC) on the synthetic model: tiled (default and 400-byte L1: 21 tiles) == reference for
// every layer. The output CRCs are printed: the logs of the host and RV32 runs are compared line by
// line.
static void test_synthetic_all_ops_tiled_equals_reference(void) {
  static nn_model_t syn;
  static nn_plan_t p_default, p_tiny;
  UT_EQ(nn_model_load(&syn, synthetic_model, synthetic_model_size, msg, sizeof(msg)), SCOUT_OK);
  UT_EQ(nn_plan_make(&p_default, &syn, 0, 0, msg, sizeof(msg)), SCOUT_OK);
  UT_EQ(nn_plan_make(&p_tiny, &syn, 0, 400, msg, sizeof(msg)), SCOUT_OK);
  UT_CHECK(p_tiny.total_tiles > p_default.total_tiles);
  nn_model_t saved = model;
  model = syn;
  nn_engine_t e;
  if (run(&p_default, NN_KERNELS_REF, NN_PATH_REFERENCE, record_cb, &e)) {
    const nn_model_header_t *h = syn.header;
    ut_print("    synthetic boxes crc ");
    ut_print_hex32(nn_model_crc32(0, nn_engine_tensor(&e, h->box_tensor), 72));
    ut_print(", scores crc ");
    ut_print_hex32(nn_model_crc32(0, nn_engine_tensor(&e, h->score_tensor), 54));
    ut_print("\n");
    const nn_plan_t *plans[2] = {&p_default, &p_tiny};
    for (uint32_t k = 0; k < 2; ++k) {
      mismatched_layers = 0;
      if (run(plans[k], NN_KERNELS_AUTO, NN_PATH_TILED, check_cb, &e)) {
        UT_EQ(mismatched_layers, 0);
      }
    }
  }
  model = saved;
}

int main(void) {
  static const ut_case_t cases[] = {
      UT_CASE(test_plan_respects_budgets),
      UT_CASE(test_reference_matches_tflite),
      UT_CASE(test_reference_kernels_match),
      UT_CASE(test_tiled_matches_reference),
      UT_CASE(test_parallel_reference_matches),
      UT_CASE(test_threads_give_the_same_bytes),
      UT_CASE(test_fused_matches_unfused),
      UT_CASE(test_small_tiles_match_reference),
      UT_CASE(test_detections_are_sorted_and_valid),
      UT_CASE(test_engine_rejects_bad_setup),
      UT_CASE(test_synthetic_all_ops_tiled_equals_reference),
  };
  return ut_run("nn_engine", cases, UT_COUNT(cases));
}
