/* scout-nn-kbench: times each hot kernel on the SSD-MobileNetV2 layer shapes at 240x320 (width
 * 1.0), reference path vs the dispatch table's AVX2 path (weights packed once, outside the timed
 * loop), and measures this CPU's sustained int8 multiply-accumulate peak with AVX2 madd, the
 * denominator of "fraction of peak". Prints figures; it is not a test.
 * Usage: scout-nn-kbench [--iters N] [--only NAME] [--kernels
 * auto|avx512|avx512vnni|avx512bw|avx2|ref] */
#define _POSIX_C_SOURCE 199309L
#include <immintrin.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "nn/nn_add.h"
#include "nn/nn_conv1x1.h"
#include "nn/nn_conv2d.h"
#include "nn/nn_depthwise_conv2d.h"
#include "nn/nn_dispatch.h"
#include "nn_peak.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int cmp_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : (x > y ? 1 : 0);
}

typedef enum kind { K_CONV, K_1X1, K_DW, K_ADD } kind_t;

typedef struct shape {
  const char *name;
  kind_t kind;
  int32_t h, w, cin, cout, stride; /* input size */
} shape_t;

/* SSD-MobileNetV2 1.0 at 240x320: the first conv, one layer of each kind per resolution. */
static const shape_t k_shapes[] = {
    {"conv0 3x3s2 3->32", K_CONV, 240, 320, 3, 32, 2},
    {"dw 3x3s1 32 @120x160", K_DW, 120, 160, 32, 32, 1},
    {"1x1 32->16 @120x160", K_1X1, 120, 160, 32, 16, 1},
    {"1x1 16->96 @120x160", K_1X1, 120, 160, 16, 96, 1},
    {"dw 3x3s2 96 @120x160", K_DW, 120, 160, 96, 96, 2},
    {"1x1 96->24 @60x80", K_1X1, 60, 80, 96, 24, 1},
    {"1x1 24->144 @60x80", K_1X1, 60, 80, 24, 144, 1},
    {"dw 3x3s1 144 @60x80", K_DW, 60, 80, 144, 144, 1},
    {"1x1 144->24 @60x80", K_1X1, 60, 80, 144, 24, 1},
    {"add 24 @60x80", K_ADD, 60, 80, 24, 24, 1},
    {"1x1 32->192 @30x40", K_1X1, 30, 40, 32, 192, 1},
    {"1x1 192->32 @30x40", K_1X1, 30, 40, 192, 32, 1},
    {"1x1 64->384 @15x20", K_1X1, 15, 20, 64, 384, 1},
    {"dw 3x3s1 384 @15x20", K_DW, 15, 20, 384, 384, 1},
    {"1x1 384->64 @15x20", K_1X1, 15, 20, 384, 64, 1},
    {"1x1 96->576 @15x20", K_1X1, 15, 20, 96, 576, 1},
    {"1x1 576->96 @15x20", K_1X1, 15, 20, 576, 96, 1},
    {"1x1 160->960 @8x10", K_1X1, 8, 10, 160, 960, 1},
    {"dw 3x3s1 960 @8x10", K_DW, 8, 10, 960, 960, 1},
    {"1x1 960->160 @8x10", K_1X1, 8, 10, 960, 160, 1},
    {"1x1 320->1280 @8x10", K_1X1, 8, 10, 320, 1280, 1},
    {"conv 3x3s2 256->512 @8x10", K_CONV, 8, 10, 256, 512, 2}, /* SSD extra feature layer */
};

typedef struct layer {
  kind_t kind;
  nn_conv_params_t p;
  nn_dims_t in, filter, out;
  nn_per_channel_quant_t q;
  nn_add_params_t add;
  double macs;
} layer_t;

static int8_t *g_in, *g_in2, *g_w, *g_out;
static void *g_pack;
static int32_t g_bias[2048], g_mult[2048], g_shift[2048];

static void make_layer(const shape_t *s, layer_t *l) {
  memset(l, 0, sizeof *l);
  l->kind = s->kind;
  const int32_t k = (s->kind == K_CONV || s->kind == K_DW) ? 3 : 1;
  int32_t oh, ow, pt, pl;
  nn_padding_compute(NN_PADDING_SAME, s->h, k, s->stride, 1, &oh, &pt);
  nn_padding_compute(NN_PADDING_SAME, s->w, k, s->stride, 1, &ow, &pl);
  l->p = (nn_conv_params_t){3, -5, s->stride, s->stride, 1, 1, pt, pl, {-5, 127}};
  l->in = (nn_dims_t){1, s->h, s->w, s->cin};
  l->out = (nn_dims_t){1, oh, ow, s->cout};
  l->filter = s->kind == K_DW ? (nn_dims_t){1, 3, 3, s->cout} : (nn_dims_t){s->cout, k, k, s->cin};
  l->q = (nn_per_channel_quant_t){g_mult, g_shift};
  l->add = (nn_add_params_t){
      3, -4, 1, 20, {1500000000, -1}, {1200000000, -1}, {1800000000, -18}, {-128, 127}};
  const double px = (double)oh * ow;
  l->macs = s->kind == K_DW    ? px * s->cout * 9
            : s->kind == K_ADD ? px * s->cout
                               : px * s->cout * k * k * s->cin;
}

static nn_conv_range_fn_t op_fn(const nn_dispatch_t *t, kind_t k) {
  return k == K_DW ? t->depthwise : (k == K_1X1 ? t->conv1x1 : t->conv2d);
}

static int prepare(const nn_dispatch_t *t, const layer_t *l, const int8_t **weights) {
  *weights = g_w;
  if (l->kind == K_ADD) {
    return 0;
  }
  nn_pack_size_fn_t size = l->kind == K_DW    ? t->depthwise_packed_size
                           : l->kind == K_1X1 ? t->conv1x1_packed_size
                                              : t->conv2d_packed_size;
  nn_pack_fn_t pack = l->kind == K_DW    ? t->depthwise_pack
                      : l->kind == K_1X1 ? t->conv1x1_pack
                                         : t->conv2d_pack;
  if (size == NULL) {
    return 0;
  }
  const size_t n = size(&l->p, &l->in, &l->filter, &l->out);
  if (n == 0) {
    return 0;
  }
  free(g_pack);
  g_pack = malloc(n);
  if (g_pack == NULL || pack(&l->p, &l->in, &l->filter, g_w, g_bias, &l->out, g_pack, n) != 0) {
    return -1;
  }
  *weights = g_pack;
  return 0;
}

static int run_once(const nn_dispatch_t *t, const layer_t *l, const int8_t *w) {
  if (l->kind == K_ADD) {
    return t->add(&l->add, g_in, g_in2, g_out, nn_dims_count(&l->out));
  }
  const nn_range_t all = nn_range_all(&l->out);
  return op_fn(t, l->kind)(&l->p, &l->q, &l->in, g_in, &l->filter, w, g_bias, &l->out, g_out, &all,
                           NULL);
}

/* Median seconds of `iters` calls after one warm-up call. */
static double time_layer(const nn_dispatch_t *t, const layer_t *l, int iters, int8_t *copy) {
  const int8_t *w;
  if (prepare(t, l, &w) != 0 || run_once(t, l, w) != 0) {
    return -1.0;
  }
  if (copy != NULL) {
    memcpy(copy, g_out, (size_t)nn_dims_count(&l->out));
  }
  double samples[101];
  if (iters > 101) {
    iters = 101;
  }
  for (int i = 0; i < iters; ++i) {
    const double t0 = now_s();
    run_once(t, l, w);
    samples[i] = now_s() - t0;
  }
  qsort(samples, (size_t)iters, sizeof samples[0], cmp_double);
  return samples[iters / 2];
}

typedef struct kbench {
  int iters;                /* 1..101 */
  const char *only;         /* a layer-name prefix, or NULL for all */
  const nn_dispatch_t *ref; /* the portable kernels */
  const nn_dispatch_t *fast;
  double peak; /* GMAC/s of the instructions the fast path uses */
  int8_t *ref_out;
} kbench_t;

/* --iters and --only; --kernels is checked by kbench_select once the buffers exist. */
static int kbench_parse(int argc, char **argv, kbench_t *x) {
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--iters") == 0 && i + 1 < argc) {
      x->iters = atoi(argv[++i]);
    } else if (strcmp(argv[i], "--kernels") == 0 && i + 1 < argc) {
      ++i;
    } else if (strcmp(argv[i], "--only") == 0 && i + 1 < argc) {
      x->only = argv[++i];
    } else {
      fprintf(stderr,
              "usage: %s [--iters N (1..101)] [--only NAME-PREFIX] [--kernels "
              "auto|avx512|avx512vnni|avx512bw|avx2|ref]\n",
              argv[0]);
      return 2;
    }
  }
  if (x->iters < 1 || x->iters > 101) {
    fprintf(stderr, "error: --iters must be in 1..101\n");
    return 2;
  }
  return 0;
}

enum { KBENCH_BIG = 240 * 320 * 32 + 64, KBENCH_WEIGHTS = 1280 * 960 };

/* Inputs, weights and quantization from srand(1): the same figures every run. */
static int kbench_alloc(kbench_t *x) {
  g_in = malloc(KBENCH_BIG);
  g_in2 = malloc(KBENCH_BIG);
  g_w = malloc(KBENCH_WEIGHTS);
  g_out = malloc(KBENCH_BIG);
  x->ref_out = malloc(KBENCH_BIG);
  if (g_in == NULL || g_in2 == NULL || g_w == NULL || g_out == NULL || x->ref_out == NULL) {
    fprintf(stderr, "error: out of memory\n");
    return 1;
  }
  srand(1);
  for (size_t i = 0; i < KBENCH_BIG; ++i) {
    g_in[i] = (int8_t)(rand() % 256 - 128);
    g_in2[i] = (int8_t)(rand() % 256 - 128);
    g_out[i] = 0;
  }
  for (size_t i = 0; i < KBENCH_WEIGHTS; ++i) {
    g_w[i] = (int8_t)(rand() % 255 - 127);
  }
  for (int i = 0; i < 2048; ++i) {
    g_bias[i] = rand() % 20001 - 10000;
    g_mult[i] = 1073741824 + rand() % 1000000000;
    g_shift[i] = -8 - rand() % 3;
  }
  return 0;
}

static const nn_dispatch_t *kernels_named(const char *k, const nn_dispatch_t *ref) {
  return strcmp(k, "avx2") == 0         ? nn_dispatch_avx2()
         : strcmp(k, "avx512vnni") == 0 ? nn_dispatch_vnni()
         : strcmp(k, "avx512") == 0     ? nn_dispatch_avx512()
         : strcmp(k, "avx512bw") == 0   ? nn_dispatch_avx512bw()
         : strcmp(k, "ref") == 0        ? ref
         : strcmp(k, "auto") == 0       ? nn_dispatch_select(NN_DISPATCH_AUTO)
                                        : NULL;
}

/* The fast table: the last --kernels, AUTO without one. */
static int kbench_select(int argc, char **argv, kbench_t *x) {
  x->ref = nn_dispatch_ref();
  x->fast = nn_dispatch_select(NN_DISPATCH_AUTO);
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--kernels") == 0 && i + 1 < argc) {
      const char *k = argv[i + 1];
      x->fast = kernels_named(k, x->ref);
      if (x->fast == NULL) {
        fprintf(stderr, "error: kernels '%s' not available on this CPU\n", k);
        return 2;
      }
    }
  }
  return 0;
}

static void kbench_print_peak(kbench_t *x) {
  const double peak_avx2 = nn_peak_madd_gmacs();
  const double peak_vnni = nn_peak_vnni_gmacs();
  const double peak_512 = nn_peak_vnni512_gmacs();
  const double peak_bw = nn_peak_madd512_gmacs();
  printf("int8 MAC peak, 1 thread: AVX2 vpmaddwd+vpaddd %.1f GMAC/s", peak_avx2);
  if (peak_vnni > 0) {
    printf(", AVX-512 VNNI vpdpbusd 256-bit %.1f GMAC/s", peak_vnni);
  }
  if (peak_512 > 0) {
    printf(", 512-bit %.1f GMAC/s", peak_512);
  }
  if (peak_bw > 0) {
    printf(", AVX-512 BW vpmaddwd+vpaddd 512-bit %.1f GMAC/s", peak_bw);
  }
  printf("\n");
  /* The denominator is the peak of the instructions the fast path uses. */
  x->peak = strcmp(x->fast->name, "avx512") == 0       ? peak_512
            : strcmp(x->fast->name, "avx512vnni") == 0 ? peak_vnni
            : strcmp(x->fast->name, "avx512bw") == 0   ? peak_bw
                                                       : peak_avx2;
  printf("fast path: %s (%%peak against %.1f GMAC/s); median of %d calls after one warm-up\n\n",
         x->fast->name, x->peak, x->iters);
}

/* One line per selected shape, then the totals; 1 when a kernel fails. */
static int kbench_table(const kbench_t *x) {
  printf("%-27s %9s %9s %9s %9s %8s %7s %s\n", "layer", "MMAC", "ref ms", "fast ms", "GMAC/s",
         "speedup", "%peak", "same");
  double tot_ref = 0, tot_fast = 0, tot_macs = 0;
  for (size_t s = 0; s < sizeof k_shapes / sizeof k_shapes[0]; ++s) {
    if (x->only != NULL && strncmp(k_shapes[s].name, x->only, strlen(x->only)) != 0) {
      continue;
    }
    layer_t l;
    make_layer(&k_shapes[s], &l);
    const double tr = time_layer(x->ref, &l, x->iters < 5 ? x->iters : 5, x->ref_out);
    const double tf = time_layer(x->fast, &l, x->iters, NULL);
    if (tr < 0 || tf < 0) {
      fprintf(stderr, "error: layer %s failed\n", k_shapes[s].name);
      return 1;
    }
    const int same = memcmp(x->ref_out, g_out, (size_t)nn_dims_count(&l.out)) == 0;
    const double g = l.macs / tf * 1e-9;
    printf("%-27s %9.2f %9.3f %9.3f %9.2f %7.1fx %6.1f%% %s\n", k_shapes[s].name, l.macs * 1e-6,
           tr * 1e3, tf * 1e3, g, tr / tf, 100.0 * g / x->peak, same ? "yes" : "NO");
    tot_ref += tr;
    tot_fast += tf;
    tot_macs += l.macs;
  }
  printf("%-27s %9.2f %9.3f %9.3f %9.2f %7.1fx %6.1f%%\n", "total", tot_macs * 1e-6, tot_ref * 1e3,
         tot_fast * 1e3, tot_macs / tot_fast * 1e-9, tot_ref / tot_fast,
         100.0 * tot_macs / tot_fast * 1e-9 / x->peak);
  return 0;
}

int main(int argc, char **argv) {
  kbench_t x = {15, NULL, NULL, NULL, 0.0, NULL};
  int rc = kbench_parse(argc, argv, &x);
  if (rc != 0) {
    return rc;
  }
  rc = kbench_alloc(&x);
  if (rc == 0) {
    rc = kbench_select(argc, argv, &x);
  }
  if (rc == 0) {
    kbench_print_peak(&x);
    rc = kbench_table(&x);
  }
  free(g_pack);
  free(x.ref_out);
  free(g_in);
  free(g_in2);
  free(g_w);
  free(g_out);
  return rc;
}
