/* The dispatch table chosen with NN_DISPATCH_AUTO (AVX2 where the CPU has it) gives exactly the
 * bytes of the portable reference kernels: random shapes, zero points, strides, paddings,
 * activations and requantization parameters, whole calls and split ranges, and the golden
 * vectors made from TFLite's reference kernels. */
#include <stdlib.h>
#include <string.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-const-variable"
#include "golden/golden_all.h"
#pragma GCC diagnostic pop
#include "nn/nn_add.h"
#include "nn/nn_conv1x1.h"
#include "nn/nn_conv2d.h"
#include "nn/nn_conv_gray.h"
#include "nn/nn_depthwise_conv2d.h"
#include "nn/nn_dispatch.h"
#include "nn/nn_host.h"
#include "scout/rng.h"
#include "test_util.h"
#include "unit.h"

#define IN_MAX (2 * 24 * 24 * 80)
#define OUT_MAX (2 * 24 * 24 * 80)
#define W_MAX (80 * 5 * 5 * 80)
#define PACK_MAX (1 << 20)

static int8_t g_in[IN_MAX];
static int8_t g_in2[IN_MAX];
static int8_t g_w[W_MAX];
static int32_t g_bias[256];
static int32_t g_mult[256];
static int32_t g_shift[256];
static int8_t g_want[OUT_MAX];
static int8_t g_got[OUT_MAX];
static uint8_t g_pack[PACK_MAX];
static rng_t g_rng;
static const nn_dispatch_t *g_fast;

typedef enum op_kind { OP_1X1 = 0, OP_CONV = 1, OP_DW = 2 } op_kind_t;

typedef struct layer {
  op_kind_t kind;
  nn_conv_params_t p;
  nn_dims_t in, filter, out;
  nn_per_channel_quant_t q;
  const int8_t *input, *weights;
  const int32_t *bias;
} layer_t;

static int32_t rnd(int32_t lo, int32_t hi) {
  return rng_uniform_int(&g_rng, lo, hi);
}

static nn_conv_range_fn_t ref_fn(op_kind_t k) {
  return k == OP_DW ? nn_depthwise_conv2d_s8_range
                    : (k == OP_1X1 ? nn_conv1x1_s8_range : nn_conv2d_s8_range);
}

static void fast_hooks(const layer_t *l, nn_conv_range_fn_t *fn, nn_pack_size_fn_t *size,
                       nn_pack_fn_t *pack) {
  if (l->kind == OP_DW) {
    *fn = g_fast->depthwise;
    *size = g_fast->depthwise_packed_size;
    *pack = g_fast->depthwise_pack;
  } else if (l->kind == OP_1X1) {
    *fn = g_fast->conv1x1;
    *size = g_fast->conv1x1_packed_size;
    *pack = g_fast->conv1x1_pack;
  } else {
    *fn = g_fast->conv2d;
    *size = g_fast->conv2d_packed_size;
    *pack = g_fast->conv2d_pack;
  }
}

/* Packs (if the table re-lays out this layer) and returns the weights the calls must pass. */
static const int8_t *fast_weights(const layer_t *l) {
  nn_conv_range_fn_t fn;
  nn_pack_size_fn_t size;
  nn_pack_fn_t pack;
  fast_hooks(l, &fn, &size, &pack);
  if (size == NULL || pack == NULL) {
    return l->weights;
  }
  const size_t n = size(&l->p, &l->in, &l->filter, &l->out);
  if (n == 0) {
    return l->weights;
  }
  UT_CHECK(n <= PACK_MAX);
  if (n > PACK_MAX) {
    return l->weights;
  }
  UT_EQ(pack(&l->p, &l->in, &l->filter, l->weights, l->bias, &l->out, g_pack, n), SCOUT_OK);
  /* A wrong size is refused. */
  UT_EQ(pack(&l->p, &l->in, &l->filter, l->weights, l->bias, &l->out, g_pack, n - 1),
        SCOUT_ERR_ARG);
  UT_EQ(pack(&l->p, &l->in, &l->filter, l->weights, l->bias, &l->out, g_pack, n), SCOUT_OK);
  return (const int8_t *)g_pack;
}

/* Reference output, then the fast table: whole, split into random bands, one lone range. */
static int32_t check_layer(const layer_t *l, const int8_t *want_or_null, const char *what) {
  const nn_scratch_t scratch = {NULL, 0};
  const int32_t n = nn_dims_count(&l->out);
  UT_CHECK(n <= OUT_MAX);
  const nn_range_t all = nn_range_all(&l->out);
  const int8_t *want = want_or_null;
  if (want == NULL) {
    memset(g_want, 0x5A, (size_t)n);
    UT_EQ(ref_fn(l->kind)(&l->p, &l->q, &l->in, l->input, &l->filter, l->weights, l->bias, &l->out,
                          g_want, &all, &scratch),
          SCOUT_OK);
    want = g_want;
  }
  nn_conv_range_fn_t fn;
  nn_pack_size_fn_t size;
  nn_pack_fn_t pack;
  fast_hooks(l, &fn, &size, &pack);
  const int8_t *w = fast_weights(l);
  memset(g_got, 0x5A, (size_t)n);
  UT_EQ(fn(&l->p, &l->q, &l->in, l->input, &l->filter, w, l->bias, &l->out, g_got, &all, &scratch),
        SCOUT_OK);
  int32_t bad = check_i8(what, g_got, want, n);
  /* Random row bands x channel slices covering the output. */
  memset(g_got, 0x5A, (size_t)n);
  const int32_t h = l->out.h, c = l->out.c;
  const int32_t rcut = rnd(0, h), ccut = rnd(0, c);
  const int32_t rows[3] = {0, rcut, h}, chs[3] = {0, ccut, c};
  for (int r = 0; r < 2; ++r) {
    for (int k = 0; k < 2; ++k) {
      const nn_range_t part = {rows[r], rows[r + 1], chs[k], chs[k + 1]};
      UT_EQ(fn(&l->p, &l->q, &l->in, l->input, &l->filter, w, l->bias, &l->out, g_got, &part,
               &scratch),
            SCOUT_OK);
    }
  }
  bad += check_i8(what, g_got, want, n);
  /* One range alone leaves every other byte untouched. */
  memset(g_got, 0x5A, (size_t)n);
  const int32_t r0 = rnd(0, h - 1), c0 = rnd(0, c - 1);
  const nn_range_t one = {r0, rnd(r0 + 1, h), c0, rnd(c0 + 1, c)};
  UT_EQ(fn(&l->p, &l->q, &l->in, l->input, &l->filter, w, l->bias, &l->out, g_got, &one, &scratch),
        SCOUT_OK);
  int32_t outside = 0;
  for (int32_t i = 0; i < n; ++i) {
    const int32_t ch = i % c, row = (i / (c * l->out.w)) % h;
    const int in =
        row >= one.row_begin && row < one.row_end && ch >= one.ch_begin && ch < one.ch_end;
    if (in ? g_got[i] != want[i] : g_got[i] != 0x5A) {
      ++outside;
    }
  }
  UT_EQ(outside, 0);
  return bad + outside;
}

static void random_quant(int32_t channels) {
  for (int32_t i = 0; i < channels; ++i) {
    g_mult[i] = (int32_t)((1u << 30) | (rng_next_u32(&g_rng) >> 2));
    const int32_t pick = rnd(0, 19);
    g_shift[i] = pick == 0 ? -31 : (pick == 1 ? 1 : (pick == 2 ? 0 : rnd(-14, -4)));
    g_bias[i] = rnd(-40000, 40000);
  }
  if (rnd(0, 9) == 0) {
    g_mult[rnd(0, channels - 1)] = 0;
  }
}

static void random_bytes(int8_t *d, int32_t n, int32_t lo, int32_t hi) {
  for (int32_t i = 0; i < n; ++i) {
    d[i] = (int8_t)rnd(lo, hi);
  }
}

static void random_act(nn_conv_params_t *p) {
  const int32_t a = rnd(0, 2);
  if (a == 0) {
    p->act.min = -128;
    p->act.max = 127;
  } else {
    p->act.min = p->output_zp;
    const int32_t top = p->output_zp + rnd(0, 127);
    p->act.max = a == 1 || top > 127 ? 127 : top;
  }
}

/* One random layer of the given kind; returns 0 when the drawn geometry has no output. */
static int random_layer(layer_t *l, op_kind_t kind, int fast_shape) {
  memset(l, 0, sizeof *l);
  l->kind = kind;
  l->in.n = rnd(0, 5) == 0 ? 2 : 1;
  l->in.h = rnd(1, 17);
  l->in.w = rnd(1, 17);
  int32_t kh = 1, kw = 1, mult = 1;
  int32_t dil = 1;
  nn_padding_t pad = NN_PADDING_VALID;
  if (kind == OP_1X1) {
    l->in.c = rnd(1, 80);
    l->p.stride_h = rnd(1, 2);
    l->p.stride_w = l->p.stride_h;
  } else if (kind == OP_CONV) {
    const int32_t ks[4] = {1, 2, 3, 5};
    kh = fast_shape ? 3 : ks[rnd(0, 3)];
    kw = fast_shape ? 3 : ks[rnd(0, 3)];
    l->in.c = fast_shape ? rnd(1, 4) : rnd(1, 12);
    l->p.stride_h = rnd(1, 2);
    l->p.stride_w = rnd(1, 2);
    dil = fast_shape ? 1 : rnd(1, 2);
    pad = (nn_padding_t)rnd(0, 1);
  } else {
    kh = kw = fast_shape ? 3 : (rnd(0, 1) ? 3 : 5);
    l->in.c = rnd(1, 72);
    mult = fast_shape ? 1 : rnd(1, 2);
    l->p.stride_h = rnd(1, 2);
    l->p.stride_w = l->p.stride_h;
    dil = fast_shape ? 1 : rnd(1, 2);
    pad = (nn_padding_t)rnd(0, 1);
  }
  l->p.dilation_h = l->p.dilation_w = dil;
  int32_t oh, ow, pt, pl;
  if (nn_padding_compute(pad, l->in.h, kh, l->p.stride_h, dil, &oh, &pt) != SCOUT_OK ||
      nn_padding_compute(pad, l->in.w, kw, l->p.stride_w, dil, &ow, &pl) != SCOUT_OK) {
    return 0;
  }
  l->p.pad_top = pt;
  l->p.pad_left = pl;
  const int32_t oc = kind == OP_DW ? l->in.c * mult : rnd(1, 70);
  l->out = (nn_dims_t){l->in.n, oh, ow, oc};
  l->filter = kind == OP_DW ? (nn_dims_t){1, kh, kw, oc} : (nn_dims_t){oc, kh, kw, l->in.c};
  l->p.input_zp = rnd(0, 3) == 0 ? (rnd(0, 1) ? -128 : 127) : rnd(-128, 127);
  l->p.output_zp = rnd(-128, 127);
  random_act(&l->p);
  random_bytes(g_in, nn_dims_count(&l->in), -128, 127);
  random_bytes(g_w, nn_dims_count(&l->filter), -127, 127);
  random_quant(oc);
  l->q.multiplier = g_mult;
  l->q.shift = g_shift;
  l->input = g_in;
  l->weights = g_w;
  l->bias = rnd(0, 4) == 0 ? NULL : g_bias;
  return 1;
}

static void test_which_path(void) {
  const nn_dispatch_t *autot = nn_dispatch_select(NN_DISPATCH_AUTO);
  UT_CHECK(autot != NULL);
  UT_CHECK(nn_dispatch_select(NN_DISPATCH_REF) == nn_dispatch_ref());
  UT_CHECK(nn_dispatch_select(7) == NULL);
  const nn_dispatch_t *avx2 = nn_dispatch_avx2(), *vnni = nn_dispatch_vnni();
  const nn_dispatch_t *z = nn_dispatch_avx512(), *bw = nn_dispatch_avx512bw();
  const char *cap = getenv("SCOUT_NN_ISA");
  if (cap != NULL && cap[0] != '\0') {
    /* An explicit choice: that table, or the reference one where the CPU lacks it. */
    UT_CHECK(strcmp(autot->name, cap) == 0 || autot == nn_dispatch_ref());
  } else {
    const nn_dispatch_t *want = z != NULL      ? z
                                : vnni != NULL ? vnni
                                : bw != NULL   ? bw
                                : avx2 != NULL ? avx2
                                               : nn_dispatch_ref();
    UT_CHECK(autot == want);
  }
  UT_CHECK(vnni == NULL || avx2 != NULL);
  UT_CHECK(z == NULL || vnni != NULL);
  UT_CHECK(z == NULL || bw != NULL); /* BW is part of the avx512 table's requirements */
  UT_CHECK(bw == NULL || avx2 != NULL);
  /* Which path ran differs between machines, so it goes to the log as a note. */
  ut_print("note: AUTO selects the '");
  ut_print(autot->name);
  ut_print("' kernels on this CPU\n");
}

static void run_random(op_kind_t kind, int fast_shape, int count, const char *what) {
  int done = 0;
  for (int t = 0; t < count * 4 && done < count; ++t) {
    layer_t l;
    if (!random_layer(&l, kind, fast_shape)) {
      continue;
    }
    const nn_range_t all = nn_range_all(&l.out);
    if (ref_fn(kind)(&l.p, &l.q, &l.in, l.input, &l.filter, l.weights, l.bias, &l.out, g_want, &all,
                     NULL) != SCOUT_OK) {
      continue; /* a geometry TFLite would not produce */
    }
    if (check_layer(&l, NULL, what) != 0) {
      return; /* first failing layer is enough output */
    }
    ++done;
  }
  UT_EQ(done, count);
}

static void test_random_conv1x1(void) {
  rng_seed(&g_rng, 101);
  run_random(OP_1X1, 1, 300, "conv1x1");
}

static void test_random_conv2d(void) {
  rng_seed(&g_rng, 202);
  run_random(OP_CONV, 1, 200, "conv2d 3x3");
  run_random(OP_CONV, 0, 200, "conv2d any");
}

static void test_random_depthwise(void) {
  rng_seed(&g_rng, 303);
  run_random(OP_DW, 1, 300, "depthwise 3x3");
  run_random(OP_DW, 0, 100, "depthwise any");
  /* Rows too wide for the cached row buffer take the per-pixel path. */
  for (int t = 0; t < 2; ++t) {
    layer_t l;
    random_layer(&l, OP_DW, 1);
    l.p.stride_h = l.p.stride_w = 1;
    l.p.pad_top = l.p.pad_left = 1;
    l.in = (nn_dims_t){1, 3, 200, t == 0 ? 112 : 120};
    l.filter = (nn_dims_t){1, 3, 3, l.in.c};
    l.out = l.in;
    random_bytes(g_in, nn_dims_count(&l.in), -128, 127);
    random_bytes(g_w, nn_dims_count(&l.filter), -127, 127);
    random_quant(l.out.c);
    l.q.multiplier = g_mult;
    l.q.shift = g_shift;
    l.input = g_in;
    l.weights = g_w;
    l.bias = g_bias;
    check_layer(&l, NULL, "depthwise wide");
  }
}

/* A 1x1 layer with the reduction depth of SSD-MobileNetV2's widest layers. */
static void test_deep_conv1x1(void) {
  rng_seed(&g_rng, 404);
  for (int t = 0; t < 4; ++t) {
    layer_t l;
    random_layer(&l, OP_1X1, 1);
    l.in = (nn_dims_t){1, 3, 5, t < 2 ? 960 : 1281};
    l.p.stride_h = l.p.stride_w = 1;
    l.filter = (nn_dims_t){t == 3 ? 29 : 64, 1, 1, l.in.c};
    l.out = (nn_dims_t){1, 3, 5, l.filter.n};
    random_bytes(g_in, nn_dims_count(&l.in), -128, 127);
    random_bytes(g_w, nn_dims_count(&l.filter), -127, 127);
    for (int32_t i = 0; i < l.out.c; ++i) {
      g_shift[i] = rnd(-18, -10);
    }
    check_layer(&l, NULL, "conv1x1 deep");
  }
}

/* Layer shapes of SSD-MobileNetV2 scaled down in area: the first 3x3 stride-2 SAME convolution
 * on a 30x40x3 frame, 3x3 depthwise over 40 and 96 channels at strides 1 and 2, and 1x1 layers
 * 96 -> 24 and 17 -> 40 on 15x20 (rows wider than the random layers above). */
static void test_ssd_sized_layers(void) {
  rng_seed(&g_rng, 707);
  for (int t = 0; t < 8; ++t) {
    layer_t l;
    while (!random_layer(&l, OP_CONV, 1)) {
    }
    l.in = (nn_dims_t){1, 30, 40, 3};
    l.filter = (nn_dims_t){32, 3, 3, 3};
    l.out = (nn_dims_t){1, 15, 20, 32};
    l.p.stride_h = l.p.stride_w = 2;
    int32_t o = 0;
    UT_EQ(nn_padding_compute(NN_PADDING_SAME, 30, 3, 2, 1, &o, &l.p.pad_top), SCOUT_OK);
    UT_EQ(nn_padding_compute(NN_PADDING_SAME, 40, 3, 2, 1, &o, &l.p.pad_left), SCOUT_OK);
    random_bytes(g_in, nn_dims_count(&l.in), -128, 127);
    random_bytes(g_w, nn_dims_count(&l.filter), -127, 127);
    random_quant(32);
    check_layer(&l, NULL, "first conv 30x40");

    const int32_t s = 1 + t % 2, c = t < 4 ? 40 : 96;
    while (!random_layer(&l, OP_DW, 1)) {
    }
    l.in = (nn_dims_t){1, 15, 20, c};
    l.filter = (nn_dims_t){1, 3, 3, c};
    l.out = (nn_dims_t){1, s == 1 ? 15 : 8, s == 1 ? 20 : 10, c};
    l.p.stride_h = l.p.stride_w = s;
    UT_EQ(nn_padding_compute(NN_PADDING_SAME, 15, 3, s, 1, &o, &l.p.pad_top), SCOUT_OK);
    UT_EQ(nn_padding_compute(NN_PADDING_SAME, 20, 3, s, 1, &o, &l.p.pad_left), SCOUT_OK);
    random_bytes(g_in, nn_dims_count(&l.in), -128, 127);
    random_bytes(g_w, nn_dims_count(&l.filter), -127, 127);
    random_quant(c);
    l.bias = t % 4 == 1 ? NULL : g_bias;
    check_layer(&l, NULL, "depthwise 15x20");

    const int32_t cin = t % 2 ? 96 : 17, cout = t % 2 ? 24 : 40;
    while (!random_layer(&l, OP_1X1, 1)) {
    }
    l.in = (nn_dims_t){1, 15, 20, cin};
    l.filter = (nn_dims_t){cout, 1, 1, cin};
    l.out = (nn_dims_t){1, 15, 20, cout};
    l.p.stride_h = l.p.stride_w = 1;
    random_bytes(g_in, nn_dims_count(&l.in), -128, 127);
    random_bytes(g_w, nn_dims_count(&l.filter), -127, 127);
    random_quant(cout);
    l.bias = t % 3 == 0 ? NULL : g_bias;
    check_layer(&l, NULL, "1x1 15x20");
    l.kind = OP_CONV;
    check_layer(&l, NULL, "1x1 as conv2d 15x20");
  }
}

/* Small layers of geometries SAME/VALID never produce: explicit paddings 0-2 on each side,
 * strides 1-3, kernels 1-4 (also non-square), dilation 1-2, batch 2. Whatever the reference
 * kernels accept, the fast table gives the same bytes. */
static void test_any_geometry(void) {
  rng_seed(&g_rng, 808);
  int32_t run = 0;
  for (int t = 0; t < 1500; ++t) {
    layer_t l;
    const op_kind_t kind = t % 3 == 0 ? OP_DW : (t % 3 == 1 ? OP_CONV : OP_1X1);
    while (!random_layer(&l, kind, 0)) {
    }
    l.in = (nn_dims_t){rnd(1, 2), rnd(1, 9), rnd(1, 9), rnd(1, kind == OP_DW ? 40 : 20)};
    const int32_t kh = kind == OP_1X1 ? 1 : (kind == OP_DW ? 3 : rnd(1, 4));
    const int32_t kw = kind == OP_1X1 ? 1 : (kind == OP_DW ? 3 : rnd(1, 4));
    l.p.stride_h = rnd(1, 3);
    l.p.stride_w = rnd(1, 3);
    l.p.dilation_h = kind == OP_CONV ? rnd(1, 2) : 1;
    l.p.dilation_w = kind == OP_CONV ? rnd(1, 2) : 1;
    l.p.pad_top = kind == OP_1X1 || t % 5 == 0 ? 0 : rnd(0, 2);
    l.p.pad_left = kind == OP_1X1 || t % 5 == 0 ? 0 : rnd(0, 2);
    const int32_t oc = kind == OP_DW ? l.in.c : rnd(1, 40);
    const int32_t oh =
        (l.in.h + 2 * l.p.pad_top - (kh - 1) * l.p.dilation_h - 1) / l.p.stride_h + 1;
    const int32_t ow =
        (l.in.w + 2 * l.p.pad_left - (kw - 1) * l.p.dilation_w - 1) / l.p.stride_w + 1;
    if (oh < 1 || ow < 1) {
      continue;
    }
    l.out = (nn_dims_t){l.in.n, oh, ow, oc};
    l.filter = kind == OP_DW ? (nn_dims_t){1, kh, kw, oc} : (nn_dims_t){oc, kh, kw, l.in.c};
    random_bytes(g_in, nn_dims_count(&l.in), -128, 127);
    random_bytes(g_w, nn_dims_count(&l.filter), -127, 127);
    random_quant(oc);
    const nn_range_t all = nn_range_all(&l.out);
    if (ref_fn(kind)(&l.p, &l.q, &l.in, l.input, &l.filter, l.weights, l.bias, &l.out, g_want, &all,
                     NULL) != SCOUT_OK) {
      continue;
    }
    if (check_layer(&l, NULL,
                    kind == OP_DW ? "any depthwise" : (kind == OP_1X1 ? "any 1x1" : "any conv")) !=
        0) {
      return;
    }
    ++run;
  }
  ut_print("  compared ");
  ut_print_i64(run);
  ut_print(" layers\n");
  UT_CHECK(run > 500);
}

/* The grayscale first convolution: on a frame replicated over 3 channels, CONV_2D with the
 * original weights, the portable gray kernel with the channel-summed weights and the table's gray
 * kernel (whole and split into ranges) give the same bytes. Random geometries and the
 * SSD-MobileNetV2 first layer (3x3 stride 2 SAME, 32 channels). */
static int16_t g_w16[W_MAX];
static int8_t g_gray[IN_MAX / 3];

static void test_gray_first_conv(void) {
  rng_seed(&g_rng, 909);
  int32_t done = 0;
  for (int t = 0; t < 400 && done < 200; ++t) {
    layer_t l;
    while (!random_layer(&l, OP_CONV, t % 2)) {
    }
    if (t < 8) {
      l.in = (nn_dims_t){1, 30, 40, 3};
      l.filter = (nn_dims_t){32, 3, 3, 3};
      l.out = (nn_dims_t){1, 15, 20, 32};
      l.p.stride_h = l.p.stride_w = 2;
      l.p.dilation_h = l.p.dilation_w = 1;
      int32_t o = 0;
      UT_EQ(nn_padding_compute(NN_PADDING_SAME, 30, 3, 2, 1, &o, &l.p.pad_top), SCOUT_OK);
      UT_EQ(nn_padding_compute(NN_PADDING_SAME, 40, 3, 2, 1, &o, &l.p.pad_left), SCOUT_OK);
      random_bytes(g_w, nn_dims_count(&l.filter), -127, 127);
      random_quant(32);
    }
    l.in.c = 3;
    l.filter.c = 3;
    if (t % 7 == 0) {
      /* the extreme weights: every channel sum at +-381 */
      for (int32_t i = 0; i < nn_dims_count(&l.filter); ++i) {
        g_w[i] = (int8_t)(t % 2 ? 127 : -127);
      }
    } else {
      random_bytes(g_w, nn_dims_count(&l.filter), -127, 127);
    }
    const int32_t px = l.in.n * l.in.h * l.in.w;
    random_bytes(g_gray, px, -128, 127);
    for (int32_t i = 0; i < px; ++i) {
      g_in[3 * i] = g_in[3 * i + 1] = g_in[3 * i + 2] = g_gray[i];
    }
    const nn_range_t all = nn_range_all(&l.out);
    const int32_t n = nn_dims_count(&l.out);
    if (n <= 0 || n > OUT_MAX ||
        nn_conv2d_s8_range(&l.p, &l.q, &l.in, g_in, &l.filter, g_w, l.bias, &l.out, g_want, &all,
                           NULL) != SCOUT_OK) {
      continue;
    }
    UT_EQ(nn_conv_gray_fold(&l.filter, g_w, g_w16), SCOUT_OK);
    const nn_dims_t gin = {l.in.n, l.in.h, l.in.w, 1};
    const nn_dims_t gf = {l.filter.n, l.filter.h, l.filter.w, 1};
    memset(g_got, 0x5A, (size_t)n);
    UT_EQ(nn_conv_gray_s8_range(&l.p, &l.q, &gin, g_gray, &gf, g_w16, l.bias, &l.out, g_got, &all),
          SCOUT_OK);
    int32_t bad = check_i8("gray ref", g_got, g_want, n);
    memset(g_got, 0x5A, (size_t)n);
    UT_EQ(g_fast->conv_gray(&l.p, &l.q, &gin, g_gray, &gf, g_w16, l.bias, &l.out, g_got, &all),
          SCOUT_OK);
    bad += check_i8("gray fast", g_got, g_want, n);
    memset(g_got, 0x5A, (size_t)n);
    const int32_t rcut = rnd(0, l.out.h), ccut = rnd(0, l.out.c);
    const int32_t rows[3] = {0, rcut, l.out.h}, chs[3] = {0, ccut, l.out.c};
    for (int r = 0; r < 2; ++r) {
      for (int k = 0; k < 2; ++k) {
        const nn_range_t part = {rows[r], rows[r + 1], chs[k], chs[k + 1]};
        UT_EQ(g_fast->conv_gray(&l.p, &l.q, &gin, g_gray, &gf, g_w16, l.bias, &l.out, g_got, &part),
              SCOUT_OK);
      }
    }
    bad += check_i8("gray fast ranges", g_got, g_want, n);
    if (bad != 0) {
      return;
    }
    ++done;
  }
  UT_EQ(done, 200);
  /* Refusals: a 3-channel input, more channels than int16 sums allow, NULL. */
  const nn_dims_t f3 = {4, 3, 3, 3}, fbig = {1, 1, 1, 259}, i3 = {1, 8, 8, 3}, o = {1, 6, 6, 4};
  const nn_conv_params_t p = {0, 0, 1, 1, 1, 1, 0, 0, {-128, 127}};
  const nn_per_channel_quant_t q = {g_mult, g_shift};
  const nn_range_t all = nn_range_all(&o);
  UT_EQ(nn_conv_gray_fold(&fbig, g_w, g_w16), SCOUT_ERR_ARG);
  UT_EQ(nn_conv_gray_fold(&f3, NULL, g_w16), SCOUT_ERR_ARG);
  UT_EQ(g_fast->conv_gray(&p, &q, &i3, g_gray, &f3, g_w16, NULL, &o, g_got, &all), SCOUT_ERR_ARG);
  const nn_dims_t i1 = {1, 8, 8, 1}, f1 = {4, 3, 3, 1};
  UT_EQ(g_fast->conv_gray(&p, &q, &i1, NULL, &f1, g_w16, NULL, &o, g_got, &all), SCOUT_ERR_ARG);
  UT_EQ(g_fast->conv_gray(&p, &q, &i1, g_gray, &f1, g_w16, NULL, &o, g_got, &all), SCOUT_OK);
}

static void test_random_add(void) {
  rng_seed(&g_rng, 505);
  for (int t = 0; t < 300; ++t) {
    const int32_t count = rnd(0, 1200);
    nn_add_params_t p;
    const nn_activation_t act = {rnd(0, 1) ? -128 : rnd(-128, 0), 127};
    const float s1 = rng_uniform_range(&g_rng, 0.002f, 0.2f);
    const float s2 = rng_uniform_range(&g_rng, 0.002f, 0.2f);
    const float so = rng_uniform_range(&g_rng, 0.004f, 0.3f);
    UT_EQ(nn_host_add_params(s1, rnd(-128, 127), s2, rnd(-128, 127), so, rnd(-128, 127), act, &p),
          SCOUT_OK);
    random_bytes(g_in, count, -128, 127);
    random_bytes(g_in2, count, -128, 127);
    UT_EQ(nn_add_s8(&p, g_in, g_in2, g_want, count), SCOUT_OK);
    memset(g_got, 0x5A, (size_t)count + 1);
    const int32_t cut = rnd(0, count);
    UT_EQ(g_fast->add(&p, g_in, g_in2, g_got, cut), SCOUT_OK);
    UT_EQ(g_fast->add(&p, g_in + cut, g_in2 + cut, g_got + cut, count - cut), SCOUT_OK);
    if (check_i8("add", g_got, g_want, count) != 0) {
      return;
    }
    UT_EQ(g_got[count], 0x5A);
    /* In place, as the engine runs residuals. */
    memcpy(g_got, g_in, (size_t)count);
    UT_EQ(g_fast->add(&p, g_got, g_in2, g_got, count), SCOUT_OK);
    check_i8("add in place", g_got, g_want, count);
  }
  nn_add_params_t bad = {0, 0, 0, 20, {1 << 30, 1}, {1 << 30, 0}, {1 << 30, 0}, {-128, 127}};
  UT_EQ(g_fast->add(&bad, g_in, g_in2, g_got, 4), SCOUT_ERR_ARG);
}

static void test_golden_conv(void) {
  int checked = 0;
  for (int i = 0; i < GOLDEN_CONV_COUNT; ++i) {
    const golden_conv_t *g = &golden_conv[i];
    layer_t l;
    memset(&l, 0, sizeof l);
    l.p.input_zp = g->in_zp;
    l.p.output_zp = g->out_zp;
    l.p.stride_h = g->stride_h;
    l.p.stride_w = g->stride_w;
    l.p.dilation_h = g->dilation_h;
    l.p.dilation_w = g->dilation_w;
    l.p.pad_top = g->pad_top;
    l.p.pad_left = g->pad_left;
    l.p.act.min = g->act_min;
    l.p.act.max = g->act_max;
    l.in = g->in;
    l.filter = g->filter;
    l.out = g->out;
    l.q.multiplier = g->mult;
    l.q.shift = g->shift;
    l.input = g->input;
    l.weights = g->filter_data;
    l.bias = g->bias;
    rng_seed(&g_rng, (uint32_t)(900 + i));
    if (g->depthwise) {
      l.kind = OP_DW;
      checked += check_layer(&l, g->output, g->name) == 0;
      continue;
    }
    l.kind = OP_CONV;
    checked += check_layer(&l, g->output, g->name) == 0;
    if (nn_conv1x1_s8_prepare(&l.p, &l.in, &l.filter, &l.out) == SCOUT_OK) {
      l.kind = OP_1X1;
      check_layer(&l, g->output, g->name);
    }
  }
  UT_EQ(checked, GOLDEN_CONV_COUNT);
}

static void test_golden_add(void) {
  for (int i = 0; i < GOLDEN_ADD_COUNT; ++i) {
    const golden_add_t *g = &golden_add[i];
    const nn_add_params_t p = {g->zp1, g->zp2, g->zpo, 20,
                               g->q1,  g->q2,  g->qo,  {g->act_min, g->act_max}};
    UT_EQ(g_fast->add(&p, g->a, g->b, g_got, g->count), SCOUT_OK);
    check_i8(g->name, g_got, g->output, g->count);
  }
  UT_CHECK(GOLDEN_ADD_COUNT >= 2);
}

/* Malformed calls: a packed buffer from another layer is refused, not read as weights. */
static void test_bad_packed(void) {
  if (g_fast->conv1x1_pack == NULL) {
    ut_print("note: no pack hooks on this path\n");
    UT_CHECK(g_fast == nn_dispatch_ref());
    return;
  }
  rng_seed(&g_rng, 606);
  layer_t l;
  random_layer(&l, OP_1X1, 1);
  l.in.c = 16;
  l.filter = (nn_dims_t){8, 1, 1, 16};
  l.out = (nn_dims_t){l.in.n, l.out.h, l.out.w, 8};
  const size_t n = g_fast->conv1x1_packed_size(&l.p, &l.in, &l.filter, &l.out);
  UT_CHECK(n > 0);
  UT_EQ(g_fast->conv1x1_pack(&l.p, &l.in, &l.filter, g_w, g_bias, &l.out, g_pack, n), SCOUT_OK);
  const nn_range_t all = nn_range_all(&l.out);
  nn_conv_params_t other = l.p;
  other.input_zp = l.p.input_zp == 0 ? 1 : 0;
  UT_EQ(g_fast->conv1x1(&other, &l.q, &l.in, g_in, &l.filter, (const int8_t *)g_pack, g_bias,
                        &l.out, g_got, &all, NULL),
        SCOUT_ERR_ARG);
  memset(g_pack, 0, 64);
  UT_EQ(g_fast->conv1x1(&l.p, &l.q, &l.in, g_in, &l.filter, (const int8_t *)g_pack, g_bias, &l.out,
                        g_got, &all, NULL),
        SCOUT_ERR_ARG);
  UT_EQ(g_fast->conv1x1_pack(&l.p, &l.in, &l.filter, NULL, g_bias, &l.out, g_pack, n),
        SCOUT_ERR_ARG);
  const size_t dn = g_fast->depthwise_packed_size(&l.p, &l.in, &l.filter, &l.out);
  UT_EQ(dn, 0); /* not a depthwise layer */
}

/* Every conv entry of the table checks the requantization of each channel of its range (shift
 * in [-31, 30], multiplier >= 0) and refuses a bad one with SCOUT_ERR_ARG, on the SIMD path
 * too; a bad channel outside the range is not read. */
static int32_t quant_status(const layer_t *l, const int8_t *w, const nn_range_t *r) {
  nn_conv_range_fn_t fn;
  nn_pack_size_fn_t size;
  nn_pack_fn_t pack;
  fast_hooks(l, &fn, &size, &pack);
  return (int32_t)fn(&l->p, &l->q, &l->in, l->input, &l->filter, w, l->bias, &l->out, g_got, r,
                     NULL);
}

static void fixed_layer(layer_t *l, op_kind_t kind, nn_dims_t in, nn_dims_t filter, nn_dims_t out) {
  memset(l, 0, sizeof *l);
  l->kind = kind;
  l->in = in;
  l->filter = filter;
  l->out = out;
  l->p = (nn_conv_params_t){3, -2, 1, 1, 1, 1, 0, 0, {-128, 127}};
  random_bytes(g_in, nn_dims_count(&in), -128, 127);
  random_bytes(g_w, nn_dims_count(&filter), -127, 127);
  for (int32_t i = 0; i < out.c; ++i) {
    g_mult[i] = 1 << 30;
    g_shift[i] = -5;
    g_bias[i] = i * 100;
  }
  l->q = (nn_per_channel_quant_t){g_mult, g_shift};
  l->input = g_in;
  l->weights = g_w;
  l->bias = g_bias;
}

static void expect_quant_checked(const layer_t *l, const char *what) {
  const int8_t *w = fast_weights(l);
  const nn_range_t all = nn_range_all(&l->out), upper = {0, l->out.h, 4, l->out.c};
  UT_EQ(quant_status(l, w, &all), SCOUT_OK);
  g_shift[3] = 31;
  const int32_t bad_shift = quant_status(l, w, &all);
  const int32_t outside = quant_status(l, w, &upper);
  g_shift[3] = -32;
  const int32_t low_shift = quant_status(l, w, &all);
  g_shift[3] = -5;
  g_mult[3] = -1;
  const int32_t bad_mult = quant_status(l, w, &all);
  g_mult[3] = 1 << 30;
  if (bad_shift != SCOUT_ERR_ARG || low_shift != SCOUT_ERR_ARG || bad_mult != SCOUT_ERR_ARG ||
      outside != SCOUT_OK) {
    ut_print("bad per-channel quantization accepted by ");
    ut_print(what);
    ut_print("\n");
  }
  UT_EQ(bad_shift, SCOUT_ERR_ARG);
  UT_EQ(low_shift, SCOUT_ERR_ARG);
  UT_EQ(bad_mult, SCOUT_ERR_ARG);
  UT_EQ(outside, SCOUT_OK);
}

static void test_bad_per_channel_quant(void) {
  rng_seed(&g_rng, 707);
  layer_t l;
  fixed_layer(&l, OP_1X1, (nn_dims_t){1, 6, 6, 16}, (nn_dims_t){8, 1, 1, 16},
              (nn_dims_t){1, 6, 6, 8});
  expect_quant_checked(&l, "conv1x1");
  fixed_layer(&l, OP_CONV, (nn_dims_t){1, 8, 8, 4}, (nn_dims_t){8, 3, 3, 4},
              (nn_dims_t){1, 6, 6, 8});
  expect_quant_checked(&l, "conv2d");
  fixed_layer(&l, OP_DW, (nn_dims_t){1, 8, 8, 16}, (nn_dims_t){1, 3, 3, 16},
              (nn_dims_t){1, 6, 6, 16});
  expect_quant_checked(&l, "depthwise");
  /* The gray first convolution (int16 folded weights, 1-channel input). */
  const nn_dims_t gi = {1, 8, 8, 1}, gf = {8, 3, 3, 1}, go = {1, 6, 6, 8};
  fixed_layer(&l, OP_CONV, gi, gf, go);
  UT_EQ(nn_conv_gray_fold(&gf, g_w, g_w16), SCOUT_OK);
  const nn_range_t all = nn_range_all(&go), upper = {0, 6, 4, 8};
  UT_EQ(g_fast->conv_gray(&l.p, &l.q, &gi, g_in, &gf, g_w16, g_bias, &go, g_got, &all), SCOUT_OK);
  g_shift[3] = 31;
  UT_EQ(g_fast->conv_gray(&l.p, &l.q, &gi, g_in, &gf, g_w16, g_bias, &go, g_got, &all),
        SCOUT_ERR_ARG);
  UT_EQ(g_fast->conv_gray(&l.p, &l.q, &gi, g_in, &gf, g_w16, g_bias, &go, g_got, &upper), SCOUT_OK);
  g_shift[3] = -5;
  g_mult[3] = -1;
  UT_EQ(g_fast->conv_gray(&l.p, &l.q, &gi, g_in, &gf, g_w16, g_bias, &go, g_got, &all),
        SCOUT_ERR_ARG);
  g_mult[3] = 1 << 30;
}

int main(void) {
  static const ut_case_t which[] = {UT_CASE(test_which_path)};
  static const ut_case_t cases[] = {
      UT_CASE(test_random_conv1x1),   UT_CASE(test_deep_conv1x1),
      UT_CASE(test_random_conv2d),    UT_CASE(test_random_depthwise),
      UT_CASE(test_random_add),       UT_CASE(test_golden_conv),
      UT_CASE(test_golden_add),       UT_CASE(test_bad_packed),
      UT_CASE(test_ssd_sized_layers), UT_CASE(test_any_geometry),
      UT_CASE(test_gray_first_conv),  UT_CASE(test_bad_per_channel_quant),
  };
  int rc = ut_run("nn_fast", which, UT_COUNT(which));
  /* Every table this CPU runs; without SIMD the reference table checks itself. */
  const nn_dispatch_t *tables[4] = {nn_dispatch_avx2(), nn_dispatch_vnni(), nn_dispatch_avx512(),
                                    nn_dispatch_avx512bw()};
  int ran = 0;
  for (int i = 0; i < 4; ++i) {
    if (tables[i] != NULL) {
      g_fast = tables[i];
      ut_print("kernels: ");
      ut_print(g_fast->name);
      ut_print("\n");
      rc |= ut_run("nn_fast", cases, UT_COUNT(cases));
      ++ran;
    }
  }
  if (ran == 0) {
    g_fast = nn_dispatch_ref();
    ut_print("kernels: ref (no SIMD table on this CPU)\n");
    rc |= ut_run("nn_fast", cases, UT_COUNT(cases));
  }
  return rc;
}
