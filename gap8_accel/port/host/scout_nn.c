// scout-nn: host command line of the int8 engine (info, run). Host-only: stdio and malloc are
// fine here; the engine itself allocates nothing.
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "nn/nn_cluster.h"
#include "nn/nn_engine.h"
#include "nn/nn_model.h"
#include "nn/nn_plan.h"
#include "nn_image.h"

static void usage(FILE *f) {
  fprintf(
      f,
      "usage: scout-nn info MODEL.bin [--json] [--l2 BYTES] [--l1 BYTES]\n"
      "       scout-nn run MODEL.bin --input FRAME.(pgm|png|npy) --out DIR\n"
      "                [--kernels ref|auto] [--threads N] [--path reference|tiled] [--dump-all]\n"
      "                [--no-gray] [--no-fuse]\n"
      "       scout-nn bench MODEL.bin [--threads N] [--iters N] [--kernels ref|auto]\n"
      "                [--path reference|tiled] [--gray] [--no-fuse] [--json]\n"
      "  info  per-layer shapes, parameters, MACs, totals, class names and the GAP8 memory plan\n"
      "  run   one inference: DIR/boxes.npy, DIR/scores.npy, DIR/detections.json (class,\n"
      "        label, score, anchor, box_px, box, COCO bbox [x, y, w, h] in pixels)\n"
      "        (--dump-all also writes DIR/layers/layer_NNN.npy, every layer's output)\n"
      "  bench latency after two warm-ups (median, min, max), GMAC/s, per-layer profile\n"
      "  --threads N: the cluster's cores (host threads); the reference path splits each\n"
      "  layer's output over them, the tiled path runs the GAP8 schedule (L1 tiles, DMA)\n"
      "  --gray / --no-gray: the first CONV_2D takes the grayscale frame once instead of its\n"
      "  copies in every input channel (same bytes); run does so for .pgm/.png frames on the\n"
      "  reference path unless --no-gray\n"
      "  --no-fuse: run a 1x1 CONV_2D and the ADD after it layer by layer instead of a few\n"
      "  rows at a time (reference path; same bytes); bench marks fused layers\n");
}

static int fail_usage(const char *what) {
  fprintf(stderr, "scout-nn: %s\n", what);
  usage(stderr);
  return 2;
}

static uint8_t *read_file(const char *path, size_t *size) {
  FILE *f = fopen(path, "rb");
  if (f == NULL) {
    fprintf(stderr, "scout-nn: %s: %s\n", path, strerror(errno));
    return NULL;
  }
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  if (n < 0) {
    fclose(f);
    fprintf(stderr, "scout-nn: %s: cannot size the file\n", path);
    return NULL;
  }
  // 16-byte aligned (the loader needs 4): aligned_alloc wants a multiple of the alignment.
  uint8_t *buf = aligned_alloc(16, ((size_t)n + 16u) & ~(size_t)15u);
  if (buf == NULL || fread(buf, 1, (size_t)n, f) != (size_t)n) {
    fclose(f);
    free(buf);
    fprintf(stderr, "scout-nn: %s: read error\n", path);
    return NULL;
  }
  fclose(f);
  *size = (size_t)n;
  return buf;
}

typedef struct loaded {
  uint8_t *buf;
  nn_model_t model;
  nn_plan_t *plan;
} loaded_t;

static int load(const char *path, uint32_t l2, uint32_t l1, loaded_t *out) {
  size_t size = 0;
  char msg[256];
  memset(out, 0, sizeof(*out));
  out->buf = read_file(path, &size);
  if (out->buf == NULL) {
    return 1;
  }
  scout_status_t st = nn_model_load(&out->model, out->buf, size, msg, sizeof(msg));
  if (st != SCOUT_OK) {
    fprintf(stderr, "scout-nn: %s: invalid model (%s): %s\n", path, scout_status_name(st), msg);
    return 1;
  }
  out->plan = malloc(sizeof(nn_plan_t));
  if (out->plan == NULL) {
    return 1;
  }
  st = nn_plan_make(out->plan, &out->model, l2, l1, msg, sizeof(msg));
  if (st != SCOUT_OK) {
    fprintf(stderr, "scout-nn: %s: no memory plan (%s): %s\n", path, scout_status_name(st), msg);
    return 1;
  }
  return 0;
}

static void unload(loaded_t *l) {
  free(l->buf);
  free(l->plan);
}

static void print_shape(FILE *f, const nn_model_tensor_t *t, int json) {
  fputs(json ? "[" : "", f);
  for (uint32_t d = 0; d < t->rank; ++d) {
    fprintf(f, json ? "%s%d" : "%s%d", d ? (json ? ", " : "x") : "", t->dims[d]);
  }
  fputs(json ? "]" : "", f);
}

// A JSON string: labels are printable ASCII (checked by the loader), so only " and \ need
// escaping.
static void print_json_str(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s != '\0'; ++s) {
    if (*s == '"' || *s == '\\') {
      fputc('\\', f);
    }
    fputc(*s, f);
  }
  fputc('"', f);
}

// The class names: a JSON list with labels_in_file, or one text line.
static void print_labels(FILE *f, const nn_model_t *m, int json) {
  fputs(json ? "  \"labels\": [" : "labels: ", f);
  for (int32_t k = 0; k < (int32_t)m->ssd->num_classes; ++k) {
    fputs(k ? ", " : "", f);
    if (json) {
      print_json_str(f, nn_model_label(m, k));
    } else {
      fputs(nn_model_label(m, k), f);
    }
  }
  if (json) {
    fprintf(f, "],\n  \"labels_in_file\": %s", m->labels != NULL ? "true" : "false");
  } else {
    fputs(m->labels != NULL ? "\n" : " (no labels in the file)\n", f);
  }
}

static const char *region_name(uint8_t r) {
  return r == NN_REGION_L2 ? "L2" : r == NN_REGION_L3 ? "L3" : "-";
}

// ---- The command line: one option table per command over one cli_t ----------------------

/// What the arguments of info, run and bench set.
typedef struct cli {
  const char *model;
  const char *input, *out;  // run
  nn_engine_options_t opt;  // run, bench
  long threads, iters;      // run, bench; bench
  unsigned long l2, l1;     // info; 0: the default budgets
  int json, dump_all, no_gray;
} cli_t;

// Applies one option (its value when it takes one); 0, or the exit status after the usage.
typedef int (*cli_apply_fn)(cli_t *c, const char *value);

typedef struct cli_option {
  const char *name;
  int takes_value;
  cli_apply_fn apply;
} cli_option_t;

typedef struct cli_command {
  const cli_option_t *options;
  size_t num_options;
  const char *unknown;  // an unknown option or one without its value
  const char *two_models;
} cli_command_t;

static cli_t cli_defaults(void) {
  cli_t c;
  memset(&c, 0, sizeof c);
  c.opt = nn_engine_options_default();
  c.threads = 1;
  c.iters = 20;
  return c;
}

static int opt_json(cli_t *c, const char *v) {
  (void)v;
  c->json = 1;
  return 0;
}

static int opt_gray(cli_t *c, const char *v) {
  (void)v;
  c->opt.gray_input = 1;
  return 0;
}

static int opt_no_gray(cli_t *c, const char *v) {
  (void)v;
  c->no_gray = 1;
  return 0;
}

static int opt_no_fuse(cli_t *c, const char *v) {
  (void)v;
  c->opt.fuse = 0;
  return 0;
}

static int opt_dump_all(cli_t *c, const char *v) {
  (void)v;
  c->dump_all = 1;
  return 0;
}

static int opt_input(cli_t *c, const char *v) {
  c->input = v;
  return 0;
}

static int opt_out(cli_t *c, const char *v) {
  c->out = v;
  return 0;
}

static int opt_kernels(cli_t *c, const char *v) {
  if (strcmp(v, "ref") == 0) {
    c->opt.kernels = NN_KERNELS_REF;
  } else if (strcmp(v, "auto") == 0) {
    c->opt.kernels = NN_KERNELS_AUTO;
  } else {
    return fail_usage("--kernels must be ref or auto");
  }
  return 0;
}

static int opt_path(cli_t *c, const char *v) {
  if (strcmp(v, "reference") == 0) {
    c->opt.path = NN_PATH_REFERENCE;
  } else if (strcmp(v, "tiled") == 0) {
    c->opt.path = NN_PATH_TILED;
  } else {
    return fail_usage("--path must be reference or tiled");
  }
  return 0;
}

// A whole decimal number in [lo, hi] (strtol: leading blanks and a sign are accepted).
static int parse_long(const char *v, long lo, long hi, long *out) {
  char *end = NULL;
  long x = strtol(v, &end, 10);
  *out = x;
  return end != v && *end == '\0' && x >= lo && x <= hi;
}

static int opt_threads(cli_t *c, const char *v) {
  if (!parse_long(v, 1, (long)NN_CLUSTER_MAX_CORES, &c->threads)) {
    return fail_usage("--threads must be 1..8");
  }
  return 0;
}

static int opt_iters(cli_t *c, const char *v) {
  if (!parse_long(v, 1, 100000, &c->iters)) {
    return fail_usage("--iters must be 1..100000");
  }
  return 0;
}

static int parse_budget(const char *v, unsigned long *out) {
  char *end = NULL;
  unsigned long x = strtoul(v, &end, 10);
  if (end == v || *end != '\0' || x == 0 || x > 0x7FFFFFFFul) {
    return fail_usage("--l1/--l2 need a positive byte count");
  }
  *out = x;
  return 0;
}

static int opt_l2(cli_t *c, const char *v) {
  return parse_budget(v, &c->l2);
}

static int opt_l1(cli_t *c, const char *v) {
  return parse_budget(v, &c->l1);
}

static const cli_option_t k_info_options[] = {
    {"--json", 0, opt_json},
    {"--l2", 1, opt_l2},
    {"--l1", 1, opt_l1},
};

static const cli_option_t k_run_options[] = {
    {"--input", 1, opt_input},     {"--out", 1, opt_out},         {"--kernels", 1, opt_kernels},
    {"--threads", 1, opt_threads}, {"--path", 1, opt_path},       {"--dump-all", 0, opt_dump_all},
    {"--no-gray", 0, opt_no_gray}, {"--no-fuse", 0, opt_no_fuse},
};

static const cli_option_t k_bench_options[] = {
    {"--json", 0, opt_json},       {"--gray", 0, opt_gray},   {"--no-fuse", 0, opt_no_fuse},
    {"--threads", 1, opt_threads}, {"--iters", 1, opt_iters}, {"--path", 1, opt_path},
    {"--kernels", 1, opt_kernels},
};

#define CLI_COMMAND(table, name, unknown_suffix)                                        \
  {                                                                                     \
    table, sizeof(table) / sizeof(table[0]), "unknown option for " name unknown_suffix, \
        name " takes one model"                                                         \
  }

static const cli_command_t k_info_cli = CLI_COMMAND(k_info_options, "info", "");
static const cli_command_t k_run_cli = CLI_COMMAND(k_run_options, "run", " (or a missing value)");
static const cli_command_t k_bench_cli =
    CLI_COMMAND(k_bench_options, "bench", " (or a missing value)");

static const cli_option_t *cli_find(const cli_command_t *cmd, const char *name) {
  for (size_t k = 0; k < cmd->num_options; ++k) {
    if (strcmp(cmd->options[k].name, name) == 0) {
      return &cmd->options[k];
    }
  }
  return NULL;
}

// Fills `c` from argv; 0, or the exit status (2) after the usage on the first bad argument.
static int cli_parse(const cli_command_t *cmd, int argc, char **argv, cli_t *c) {
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    const cli_option_t *o = cli_find(cmd, a);
    if (o != NULL && (!o->takes_value || v != NULL)) {
      int rc = o->apply(c, v);
      if (rc != 0) {
        return rc;
      }
      i += o->takes_value;
    } else if (a[0] == '-') {
      return fail_usage(cmd->unknown);
    } else if (c->model == NULL) {
      c->model = a;
    } else {
      return fail_usage(cmd->two_models);
    }
  }
  return 0;
}

// ---- info: per-layer table (or JSON) and totals ----------------------------------------------

typedef struct info_ctx {
  const cli_t *cli;
  loaded_t L;
  FILE *o;
  uint64_t macs, params;
} info_ctx_t;

static void info_header(info_ctx_t *x) {
  if (x->cli->json) {
    fprintf(x->o, "{\n  \"model\": \"%s\",\n  \"layers\": [\n", x->cli->model);
  } else {
    fprintf(x->o, "%-4s %-18s %-16s %-16s %9s %11s %6s %5s %5s %6s %-3s\n", "#", "op", "input",
            "output", "params", "MACs", "tiles", "rows", "ch", "L1", "out");
  }
}

static void info_layer_json(const info_ctx_t *x, uint32_t li, uint64_t lm, uint32_t lp) {
  const nn_model_t *m = &x->L.model;
  const nn_plan_t *p = x->L.plan;
  const nn_model_layer_t *l = &m->layers[li];
  const nn_plan_layer_t *pl = &p->layers[li];
  FILE *o = x->o;
  fprintf(o, "    {\"index\": %u, \"op\": \"%s\", \"inputs\": [", li, nn_model_op_name(l->op));
  for (uint32_t k = 0; k < l->num_inputs; ++k) {
    fputs(k ? ", " : "", o);
    print_shape(o, &m->tensors[nn_model_layer_input(m, l, k)], 1);
  }
  fputs("], \"output\": ", o);
  print_shape(o, &m->tensors[l->output], 1);
  fprintf(o, ", \"output_tensor\": %u, \"params\": %u, \"macs\": %llu", l->output, lp,
          (unsigned long long)lm);
  if (l->op == NN_OP_CONV_2D || l->op == NN_OP_DEPTHWISE_CONV_2D) {
    fprintf(o,
            ", \"kernel\": [%u, %u], \"stride\": [%u, %u], \"pads\": [%d, %d, %d, %d], "
            "\"act\": [%d, %d]",
            l->kernel_h, l->kernel_w, l->stride_h, l->stride_w, l->pad_top, l->pad_left,
            l->pad_bottom, l->pad_right, l->act_min, l->act_max);
  }
  fprintf(o,
          ", \"tiles\": %u, \"tile_rows\": %u, \"tile_ch\": %u, \"tile_elems\": %u, "
          "\"l1_bytes\": %u, "
          "\"l3_bytes\": %u, \"output_region\": \"%s\", \"output_offset\": %u}%s\n",
          pl->tiles, pl->tile_rows, pl->tile_ch, pl->tile_elems, pl->l1_bytes, pl->l3_bytes,
          region_name(p->tensors[l->output].region), p->tensors[l->output].offset,
          li + 1 < m->header->num_layers ? "," : "");
}

static void info_layer_text(const info_ctx_t *x, uint32_t li, uint64_t lm, uint32_t lp) {
  const nn_model_t *m = &x->L.model;
  const nn_plan_t *p = x->L.plan;
  const nn_model_layer_t *l = &m->layers[li];
  const nn_model_tensor_t *in = &m->tensors[nn_model_layer_input(m, l, 0)];
  const nn_model_tensor_t *out = &m->tensors[l->output];
  const nn_plan_layer_t *pl = &p->layers[li];
  char a[32], b[32];
  snprintf(a, sizeof a, "%dx%dx%dx%d", in->dims[0], in->dims[1], in->dims[2], in->dims[3]);
  snprintf(b, sizeof b, "%dx%dx%dx%d", out->dims[0], out->dims[1], out->dims[2], out->dims[3]);
  fprintf(x->o, "%-4u %-18s %-16s %-16s %9u %11llu %6u %5u %5u %6u %-3s\n", li,
          nn_model_op_name(l->op), a, b, lp, (unsigned long long)lm, pl->tiles, pl->tile_rows,
          pl->tile_ch, pl->l1_bytes, region_name(p->tensors[l->output].region));
}

static void info_layers(info_ctx_t *x) {
  const nn_model_t *m = &x->L.model;
  for (uint32_t li = 0; li < m->header->num_layers; ++li) {
    const nn_model_layer_t *l = &m->layers[li];
    uint64_t lm = nn_model_layer_macs(m, l);
    uint32_t lp = nn_model_layer_params(m, l);
    x->macs += lm;
    x->params += lp;
    if (x->cli->json) {
      info_layer_json(x, li, lm, lp);
    } else {
      info_layer_text(x, li, lm, lp);
    }
  }
}

static void info_totals_json(const info_ctx_t *x, size_t arena) {
  const nn_model_t *m = &x->L.model;
  const nn_plan_t *p = x->L.plan;
  const nn_model_tensor_t *in = &m->tensors[m->header->input_tensor];
  fprintf(x->o,
          "  ],\n  \"num_layers\": %u,\n  \"num_tensors\": %u,\n  \"input\": [%d, %d, %d, %d],\n"
          "  \"anchors\": %u,\n  \"classes\": %u,\n  \"params\": %llu,\n  \"macs\": %llu,\n"
          "  \"l2_budget_bytes\": %u,\n  \"l1_budget_bytes\": %u,\n  \"l2_peak_bytes\": %u,\n"
          "  \"l3_peak_bytes\": %u,\n  \"l3_tensors\": %u,\n  \"l1_peak_bytes\": %u,\n"
          "  \"l3_traffic_bytes\": %llu,\n  \"total_tiles\": %u,\n  \"arena_bytes\": %zu,\n",
          m->header->num_layers, m->header->num_tensors, in->dims[0], in->dims[1], in->dims[2],
          in->dims[3], m->ssd->num_anchors, m->ssd->num_classes, (unsigned long long)x->params,
          (unsigned long long)x->macs, p->l2_budget, p->l1_budget, p->l2_peak_bytes,
          p->l3_peak_bytes, p->l3_tensors, p->l1_peak_bytes,
          (unsigned long long)p->l3_traffic_bytes, p->total_tiles, arena);
  print_labels(x->o, m, 1);
  fputs("\n}\n", x->o);
}

static void info_totals_text(const info_ctx_t *x, size_t arena) {
  const nn_model_t *m = &x->L.model;
  const nn_plan_t *p = x->L.plan;
  const nn_model_tensor_t *in = &m->tensors[m->header->input_tensor];
  fprintf(x->o, "\nlayers %u, tensors %u, input %dx%dx%dx%d, anchors %u, classes %u\n",
          m->header->num_layers, m->header->num_tensors, in->dims[0], in->dims[1], in->dims[2],
          in->dims[3], m->ssd->num_anchors, m->ssd->num_classes);
  fprintf(x->o, "params %llu (%.2f M), macs %llu (%.1f M)\n", (unsigned long long)x->params,
          (double)x->params / 1e6, (unsigned long long)x->macs, (double)x->macs / 1e6);
  fprintf(x->o,
          "memory plan: l2_peak_bytes %u (budget %u), l3_peak_bytes %u (%u tensors spilled), "
          "l1_peak_bytes %u (budget %u), l3_traffic_bytes %llu, tiles %u, host arena %zu bytes\n",
          p->l2_peak_bytes, p->l2_budget, p->l3_peak_bytes, p->l3_tensors, p->l1_peak_bytes,
          p->l1_budget, (unsigned long long)p->l3_traffic_bytes, p->total_tiles, arena);
  print_labels(x->o, m, 0);
}

static int cmd_info(int argc, char **argv) {
  cli_t c = cli_defaults();
  int rc = cli_parse(&k_info_cli, argc, argv, &c);
  if (rc != 0) {
    return rc;
  }
  if (c.model == NULL) {
    return fail_usage("info needs a model");
  }
  info_ctx_t x = {.cli = &c, .o = stdout};
  if (load(c.model, (uint32_t)c.l2, (uint32_t)c.l1, &x.L) != 0) {
    unload(&x.L);
    return 1;
  }
  info_header(&x);
  info_layers(&x);
  size_t arena = nn_engine_arena_size(&x.L.model, x.L.plan);
  if (c.json) {
    info_totals_json(&x, arena);
  } else {
    info_totals_text(&x, arena);
  }
  unload(&x.L);
  return 0;
}

// ---- run: one inference on a file, its outputs written to a folder --------------------------

typedef struct dump {
  const char *dir;
  const nn_model_t *model;
  int failed;
} dump_t;

static void dump_layer(void *user, uint32_t li, const int8_t *data, uint32_t bytes) {
  dump_t *d = (dump_t *)user;
  char path[4096];
  (void)bytes;
  snprintf(path, sizeof path, "%s/layers/layer_%03u.npy", d->dir, li);
  const nn_model_tensor_t *t = &d->model->tensors[d->model->layers[li].output];
  if (nn_image_write_npy(path, data, t->dims, t->rank) != 0) {
    d->failed = 1;
  }
}

static int make_dir(const char *path) {
  if (mkdir(path, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "scout-nn: cannot create %s: %s\n", path, strerror(errno));
    return 1;
  }
  return 0;
}

static int is_frame(const char *path) {
  size_t n = strlen(path);
  return n >= 4 && (strcmp(path + n - 4, ".pgm") == 0 || strcmp(path + n - 4, ".png") == 0);
}

enum { RUN_MAX_DETECTIONS = 100 };

typedef struct run_ctx {
  cli_t *cli;
  loaded_t L;
  void *arena;
  size_t arena_size;
  nn_engine_t e;
  dump_t dump;
  nn_ssd_detection_t det[RUN_MAX_DETECTIONS];
  int32_t count;
  char msg[256];
} run_ctx_t;

static void *alloc_arena(size_t size) {
  return aligned_alloc(16, (size + 15u) & ~(size_t)15u);
}

// Model, plan, arena, engine and the input tensor from the file.
static int run_load(run_ctx_t *x) {
  cli_t *c = x->cli;
  if (load(c->model, 0, 0, &x->L) != 0) {
    return 1;
  }
  x->arena_size = nn_engine_arena_size(&x->L.model, x->L.plan);
  x->arena = alloc_arena(x->arena_size);
  if (x->arena == NULL) {
    fprintf(stderr, "scout-nn: out of memory (%zu bytes of arena)\n", x->arena_size);
    return 1;
  }
  // A frame (not a tensor) is one grayscale image: give it once to the first convolution.
  c->opt.gray_input = !c->no_gray && c->opt.path == NN_PATH_REFERENCE && is_frame(c->input) &&
                      nn_engine_gray_supported(&x->L.model);
  if (nn_engine_init(&x->e, &x->L.model, x->L.plan, &c->opt, x->arena, x->arena_size, x->msg,
                     sizeof x->msg) != SCOUT_OK) {
    fprintf(stderr, "scout-nn: %s: %s\n", c->model, x->msg);
    return 1;
  }
  nn_model_tensor_t it = x->L.model.tensors[x->L.model.header->input_tensor];
  it.dims[3] = nn_engine_input_channels(&x->e);
  if (nn_image_load_input(c->input, &it, nn_engine_input(&x->e), x->msg, sizeof x->msg) != 0) {
    fprintf(stderr, "scout-nn: %s: %s\n", c->input, x->msg);
    return 1;
  }
  return 0;
}

// The output folder, and its layers/ sub-folder with the per-layer callback for --dump-all.
static int run_prepare_out(run_ctx_t *x) {
  const cli_t *c = x->cli;
  if (make_dir(c->out) != 0) {
    return 1;
  }
  if (c->dump_all) {
    char sub[4096];
    snprintf(sub, sizeof sub, "%s/layers", c->out);
    if (make_dir(sub) != 0) {
      return 1;
    }
    nn_engine_set_callback(&x->e, dump_layer, &x->dump);
  }
  return 0;
}

static int run_infer(run_ctx_t *x) {
  const cli_t *c = x->cli;
  // The tiled path always runs on the cluster; the reference path only splits its layers
  // over threads when there is more than one.
  int cluster = c->opt.path == NN_PATH_TILED || c->threads > 1;
  if (cluster && nn_cluster_open((uint32_t)c->threads) != SCOUT_OK) {
    fprintf(stderr, "scout-nn: cannot open the cluster with %ld cores\n", c->threads);
    return 1;
  }
  scout_status_t st = nn_engine_run(&x->e);
  if (cluster) {
    nn_cluster_close();
  }
  if (st != SCOUT_OK || x->dump.failed) {
    fprintf(stderr, "scout-nn: inference failed: %s\n",
            x->dump.failed ? "cannot write a layer dump" : scout_status_name(st));
    return 1;
  }
  st = nn_engine_detect(&x->e, x->det, RUN_MAX_DETECTIONS, &x->count);
  if (st != SCOUT_OK) {
    fprintf(stderr, "scout-nn: post-processing failed: %s\n", scout_status_name(st));
    return 1;
  }
  return 0;
}

static int run_write_tensor(const run_ctx_t *x, const char *file, uint32_t tensor) {
  char p[4096];
  const nn_model_tensor_t *t = &x->L.model.tensors[tensor];
  snprintf(p, sizeof p, "%s/%s", x->cli->out, file);
  return nn_image_write_npy(p, nn_engine_tensor(&x->e, tensor), t->dims, t->rank);
}

static int32_t clamp_px(int32_t v, int32_t hi) {
  return v < 0 ? 0 : v > hi ? hi : v;
}

// One entry of detections.json: the engine's fields, the class name and the COCO box.
static void run_write_detection(FILE *f, const nn_model_t *m, const nn_ssd_detection_t *q) {
  // COCO [x, y, w, h] from {ymin, xmin, ymax, xmax}, clipped to the image (the pixel box is not).
  const int32_t ih = m->ssd->image_h, iw = m->ssd->image_w;
  const int32_t y0 = clamp_px(q->box_px[0], ih), x0 = clamp_px(q->box_px[1], iw);
  const int32_t y1 = clamp_px(q->box_px[2], ih), x1 = clamp_px(q->box_px[3], iw);
  fprintf(f, "\n    {\"class\": %d, \"label\": ", q->class_id);
  print_json_str(f, nn_model_label(m, q->class_id));
  fprintf(f,
          ", \"score\": %.5f, \"anchor\": %d, \"box_px\": [%d, %d, %d, %d], "
          "\"box\": [%.5f, %.5f, %.5f, %.5f], \"bbox\": [%d, %d, %d, %d]}",
          q->score_q16 / 65536.0, q->anchor, q->box_px[0], q->box_px[1], q->box_px[2], q->box_px[3],
          q->box_q16[0] / 65536.0, q->box_q16[1] / 65536.0, q->box_q16[2] / 65536.0,
          q->box_q16[3] / 65536.0, x0, y0, x1 > x0 ? x1 - x0 : 0, y1 > y0 ? y1 - y0 : 0);
}

static int run_write_detections(const run_ctx_t *x) {
  char p[4096];
  snprintf(p, sizeof p, "%s/detections.json", x->cli->out);
  FILE *f = fopen(p, "w");
  if (f == NULL) {
    fprintf(stderr, "scout-nn: %s: %s\n", p, strerror(errno));
    return 1;
  }
  fprintf(f, "{\n  \"image_h\": %u,\n  \"image_w\": %u,\n  \"count\": %d,\n  \"detections\": [",
          x->L.model.ssd->image_h, x->L.model.ssd->image_w, x->count);
  for (int32_t k = 0; k < x->count; ++k) {
    fputs(k ? "," : "", f);
    run_write_detection(f, &x->L.model, &x->det[k]);
  }
  fprintf(f, "\n  ]\n}\n");
  fclose(f);
  return 0;
}

static int run_report(const run_ctx_t *x) {
  const nn_model_header_t *h = x->L.model.header;
  if (run_write_tensor(x, "boxes.npy", h->box_tensor) != 0 ||
      run_write_tensor(x, "scores.npy", h->score_tensor) != 0 || run_write_detections(x) != 0) {
    return 1;
  }
  printf("scout-nn: %d detections -> %s\n", x->count, x->cli->out);
  return 0;
}

static int cmd_run(int argc, char **argv) {
  cli_t c = cli_defaults();
  int rc = cli_parse(&k_run_cli, argc, argv, &c);
  if (rc != 0) {
    return rc;
  }
  if (c.model == NULL || c.input == NULL || c.out == NULL) {
    return fail_usage("run needs MODEL.bin, --input and --out");
  }
  run_ctx_t x;
  memset(&x, 0, sizeof x);
  x.cli = &c;
  x.dump = (dump_t){c.out, &x.L.model, 0};
  rc = run_load(&x) || run_prepare_out(&x) || run_infer(&x) || run_report(&x);
  free(x.arena);
  unload(&x.L);
  return rc;
}

// ---- bench: latency and per-layer profile on a pseudo-random input ------------------------

static double now_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

typedef struct bench_ctx {
  const cli_t *cli;
  loaded_t L;
  uint32_t nl;
  void *arena;
  size_t arena_size;
  double *total;  // [iters] ms per inference
  double *per;    // [iters][nl] ms per layer
  double *col;    // [iters] scratch: one layer's times
  nn_engine_t e;
  char msg[256];
} bench_ctx_t;

// The same input every run: an LCG over the input's bytes.
static void bench_fill_input(bench_ctx_t *x) {
  const nn_model_tensor_t *it = &x->L.model.tensors[x->L.model.header->input_tensor];
  int8_t *in = nn_engine_input(&x->e);
  uint32_t seed = 12345u;
  uint32_t in_bytes =
      nn_model_tensor_bytes(it) / (uint32_t)it->dims[3] * (uint32_t)nn_engine_input_channels(&x->e);
  for (uint32_t i = 0; i < in_bytes; ++i) {
    seed = seed * 1664525u + 1013904223u;
    in[i] = (int8_t)(seed >> 24);
  }
}

static int bench_load(bench_ctx_t *x) {
  const cli_t *c = x->cli;
  if (load(c->model, 0, 0, &x->L) != 0) {
    return 1;
  }
  size_t iters = (size_t)c->iters;
  x->nl = x->L.model.header->num_layers;
  x->arena_size = nn_engine_arena_size(&x->L.model, x->L.plan);
  x->arena = alloc_arena(x->arena_size);
  x->total = calloc(iters, sizeof(double));
  x->per = calloc(iters * x->nl, sizeof(double));
  x->col = calloc(iters, sizeof(double));
  if (x->arena == NULL || x->total == NULL || x->per == NULL || x->col == NULL) {
    fprintf(stderr, "scout-nn: out of memory\n");
    return 1;
  }
  if (nn_engine_init(&x->e, &x->L.model, x->L.plan, &c->opt, x->arena, x->arena_size, x->msg,
                     sizeof x->msg) != SCOUT_OK) {
    fprintf(stderr, "scout-nn: %s: %s\n", c->model, x->msg);
    return 1;
  }
  bench_fill_input(x);
  return 0;
}

// Two warm-up inferences, then `iters` timed ones layer by layer.
static scout_status_t bench_iterate(bench_ctx_t *x) {
  scout_status_t st = SCOUT_OK;
  for (int w = 0; w < 2 && st == SCOUT_OK; ++w) {
    st = nn_engine_run(&x->e);
  }
  for (long k = 0; k < x->cli->iters && st == SCOUT_OK; ++k) {
    double t0 = now_ms();
    for (uint32_t li = 0; li < x->nl && st == SCOUT_OK; ++li) {
      double a = now_ms();
      st = nn_engine_run_layer(&x->e, li);
      x->per[(size_t)k * x->nl + li] = now_ms() - a;
    }
    x->total[k] = now_ms() - t0;
  }
  return st;
}

static int bench_measure(bench_ctx_t *x) {
  const cli_t *c = x->cli;
  int cluster = c->opt.path == NN_PATH_TILED || c->threads > 1;
  if (cluster && nn_cluster_open((uint32_t)c->threads) != SCOUT_OK) {
    fprintf(stderr, "scout-nn: cannot open the cluster\n");
    return 1;
  }
  scout_status_t st = bench_iterate(x);
  if (cluster) {
    nn_cluster_close();
  }
  if (st != SCOUT_OK) {
    fprintf(stderr, "scout-nn: inference failed: %s\n", scout_status_name(st));
    return 1;
  }
  return 0;
}

static void bench_print_summary(const bench_ctx_t *x, uint64_t macs) {
  const cli_t *c = x->cli;
  const nn_engine_options_t *opt = &c->opt;
  long iters = c->iters;
  qsort(x->total, (size_t)iters, sizeof(double), cmp_double);
  double med = x->total[iters / 2], mn = x->total[0], mx = x->total[iters - 1];
  double gmacs = (double)macs / (med * 1e6);
  const char *kernels = opt->kernels == NN_KERNELS_REF ? "ref" : "auto";
  const char *path = opt->path == NN_PATH_TILED ? "tiled" : "reference";
  if (c->json) {
    printf(
        "{\n  \"model\": \"%s\",\n  \"threads\": %ld,\n  \"kernels\": \"%s\",\n  \"path\": "
        "\"%s\",\n  \"gray\": %s,\n  \"fuse\": %s,\n"
        "  \"iters\": %ld,\n  \"macs\": %llu,\n  \"median_ms\": %.4f,\n  \"min_ms\": %.4f,\n"
        "  \"max_ms\": %.4f,\n  \"gmacs\": %.4f,\n  \"layers\": [\n",
        c->model, c->threads, kernels, path, opt->gray_input ? "true" : "false",
        opt->fuse ? "true" : "false", iters, (unsigned long long)macs, med, mn, mx, gmacs);
  } else {
    printf("%s: %ld iterations, %ld thread(s), %s kernels, %s path%s%s\n", c->model, iters,
           c->threads, kernels, path, opt->gray_input ? ", grayscale input" : "",
           opt->fuse ? "" : ", no fusion");
    printf("median %.3f ms, min %.3f ms, max %.3f ms, %.1f M MACs, %.2f GMAC/s\n\n", med, mn, mx,
           (double)macs / 1e6, gmacs);
    printf("%-4s %-18s %-16s %10s %11s %8s\n", "#", "op", "output", "ms", "MACs", "GMAC/s");
  }
}

// One layer's line: its median time over the iterations (and, in JSON, its fastest one: on a
// shared machine the sum of the layers' minima shows what preemption hides in the medians).
static void bench_print_layer(const bench_ctx_t *x, uint32_t li) {
  long iters = x->cli->iters;
  for (long k = 0; k < iters; ++k) {
    x->col[k] = x->per[(size_t)k * x->nl + li];
  }
  qsort(x->col, (size_t)iters, sizeof(double), cmp_double);
  double ms = x->col[iters / 2], fastest = x->col[0];
  const nn_model_layer_t *l = &x->L.model.layers[li];
  const nn_model_tensor_t *o = &x->L.model.tensors[l->output];
  uint64_t lm = nn_model_layer_macs(&x->L.model, l);
  double lg = ms > 0 ? (double)lm / (ms * 1e6) : 0.0;
  int fu = nn_engine_layer_fusion(&x->e, li);
  // A fused pair's time is all in its first layer (the convolution, ADD included).
  const char *fname = fu == NN_FUSE_HEAD ? "head" : fu == NN_FUSE_TAIL ? "tail" : "none";
  if (x->cli->json) {
    printf(
        "    {\"index\": %u, \"op\": \"%s\", \"ms\": %.4f, \"min_ms\": %.4f, \"macs\": %llu, "
        "\"gmacs\": %.4f, \"fused\": \"%s\"}%s\n",
        li, nn_model_op_name(l->op), ms, fastest, (unsigned long long)lm, lg, fname,
        li + 1 < x->nl ? "," : "");
  } else {
    char b[32];
    snprintf(b, sizeof b, "%dx%dx%dx%d", o->dims[0], o->dims[1], o->dims[2], o->dims[3]);
    printf("%-4u %-18s %-16s %10.4f %11llu %8.2f%s\n", li, nn_model_op_name(l->op), b, ms,
           (unsigned long long)lm, lg,
           fu == NN_FUSE_HEAD   ? "  fused with the ADD after it"
           : fu == NN_FUSE_TAIL ? "  fused into the layer before"
                                : "");
  }
}

static int bench_report(const bench_ctx_t *x) {
  uint64_t macs = 0;
  for (uint32_t li = 0; li < x->nl; ++li) {
    macs += nn_model_layer_macs(&x->L.model, &x->L.model.layers[li]);
  }
  bench_print_summary(x, macs);
  for (uint32_t li = 0; li < x->nl; ++li) {
    bench_print_layer(x, li);
  }
  if (x->cli->json) {
    printf("  ]\n}\n");
  }
  return 0;
}

static int cmd_bench(int argc, char **argv) {
  cli_t c = cli_defaults();
  int rc = cli_parse(&k_bench_cli, argc, argv, &c);
  if (rc != 0) {
    return rc;
  }
  if (c.model == NULL) {
    return fail_usage("bench needs a model");
  }
  bench_ctx_t x;
  memset(&x, 0, sizeof x);
  x.cli = &c;
  rc = bench_load(&x) || bench_measure(&x) || bench_report(&x);
  free(x.arena);
  free(x.total);
  free(x.per);
  free(x.col);
  unload(&x.L);
  return rc;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0) {
    usage(stdout);
    return 0;
  }
  if (strcmp(argv[1], "info") == 0) {
    return cmd_info(argc - 2, argv + 2);
  }
  if (strcmp(argv[1], "run") == 0) {
    return cmd_run(argc - 2, argv + 2);
  }
  if (strcmp(argv[1], "bench") == 0) {
    return cmd_bench(argc - 2, argv + 2);
  }
  return fail_usage("unknown command");
}
