/* The 256-bit CONV_2D GEMM shared by the AVX2 (int16 pairs) and AVX-512 VNNI (uint8 x int8
 * quads) tables: the micro-kernels, per-group constants, the requantizing epilogue, the micro-tile
 * dispatch and the driver conv_run over output pixels. Included by one .c file each, so it is
 * compiled under that file's ISA flags. The includer defines before it: CONV_MAGIC, CONV_MR,
 * CONV_KMAX, conv_header_t, the element types conv_a_t (A rows) and conv_w_t (packed weights),
 * CONV_KSTEP (A elements per int32 lane), conv_bcast(a) (one lane's A elements in all 8 lanes),
 * conv_mac(acc, x, w) (acc += the lane's products), im2col_row(dst, p, id, in_b, h, oy, ox) and
 * FILL_ROW(row, px, k, kp). */
#ifndef NN_X86_CONV_TILE_H
#define NN_X86_CONV_TILE_H

#include <immintrin.h>
#include <string.h>

#include "nn_x86_requant.h"

/* Bias and requantization constants of one group of 8 output channels. */
typedef struct conv_group {
  __m256i bias;
  x86_rq_t rq;
} conv_group_t;

#define CONV_GMAX 128 /* groups whose constants are precomputed at a time */

typedef struct conv_out_ctx {
  const int32_t *bias; /* folded, padded to whole groups */
  const nn_per_channel_quant_t *quant;
  int32_t n;                    /* output channels */
  int32_t ch_begin, ch_end;     /* range */
  __m128i zp, lo, hi;           /* int16 lanes */
  __m256i zp2, lo2, hi2;        /* the same in 16 int16 lanes */
  const struct conv_group *grp; /* constants of groups [g_first, ...) */
  int32_t g_first;
} conv_out_ctx_t;

static inline void store_part(int8_t *dst, const int8_t *src, int32_t base, int32_t count,
                              int32_t lo, int32_t hi) {
  int32_t b = base > lo ? base : lo;
  int32_t e = base + count < hi ? base + count : hi;
  if (e > b) {
    memcpy(dst + (b - base), src + (b - base), (size_t)(e - b));
  }
}

static inline __attribute__((always_inline)) void conv_epilogue(const conv_out_ctx_t *c, int32_t g,
                                                                int mr, int nr,
                                                                __m256i acc[CONV_MR][2],
                                                                int8_t *const *out) {
  const int32_t base = g * 8;
  const conv_group_t *gp = c->grp + (g - c->g_first);
  const int32_t width = nr * 8;
  const int full = base >= c->ch_begin && base + width <= c->ch_end;
#pragma GCC unroll 6
  for (int i = 0; i < CONV_MR; ++i) {
    if (i >= mr) {
      continue;
    }
    int8_t *dst = out[i] + base;
    if (nr > 1) {
      const __m256i v0 = x86_mbqm(_mm256_add_epi32(acc[i][0], gp[0].bias), &gp[0].rq);
      const __m256i v1 = x86_mbqm(_mm256_add_epi32(acc[i][1], gp[1].bias), &gp[1].rq);
      __m256i p = _mm256_permute4x64_epi64(_mm256_packs_epi32(v0, v1), 0xD8);
      p = _mm256_min_epi16(_mm256_max_epi16(_mm256_adds_epi16(p, c->zp2), c->lo2), c->hi2);
      const __m128i r = _mm_packs_epi16(_mm256_castsi256_si128(p), _mm256_extracti128_si256(p, 1));
      if (full) {
        _mm_storeu_si128((__m128i *)dst, r);
      } else {
        int8_t tmp[16];
        _mm_storeu_si128((__m128i *)tmp, r);
        store_part(dst, tmp, base, 16, c->ch_begin, c->ch_end);
      }
    } else {
      const __m256i v0 = x86_mbqm(_mm256_add_epi32(acc[i][0], gp[0].bias), &gp[0].rq);
      __m128i l = _mm_packs_epi32(_mm256_castsi256_si128(v0), _mm256_extracti128_si256(v0, 1));
      l = _mm_min_epi16(_mm_max_epi16(_mm_adds_epi16(l, c->zp), c->lo), c->hi);
      const __m128i r = _mm_packs_epi16(l, l);
      if (full) {
        _mm_storel_epi64((__m128i *)dst, r);
      } else {
        int8_t tmp[16];
        _mm_storeu_si128((__m128i *)tmp, r);
        store_part(dst, tmp, base, 8, c->ch_begin, c->ch_end);
      }
    }
  }
}

/* acc[i][j] = sum over the reduction of A row i x weight group j (CONV_KSTEP taps per lane). */
/* Full 6-pixel tiles with named accumulators: GCC keeps them in registers without the copies it
 * inserts around an accumulator array in the loop. */
#define C_MAC(i, j, w) c##i##j = conv_mac(c##i##j, x_, w)
#define C_ROW(i, NR2)                                                            \
  do {                                                                           \
    const __m256i x_ = conv_bcast(a + (size_t)(i)*kp + (size_t)kk * CONV_KSTEP); \
    C_MAC(i, 0, w0);                                                             \
    if (NR2) {                                                                   \
      C_MAC(i, 1, w1);                                                           \
    }                                                                            \
  } while (0)

#define C_MICRO6(NAME, NR2)                                                                     \
  static void NAME(const conv_a_t *a, int32_t kp, const conv_w_t *b0, const conv_w_t *b1,       \
                   __m256i acc[CONV_MR][2]) {                                                   \
    __m256i c00 = _mm256_setzero_si256(), c10 = c00, c20 = c00, c30 = c00, c40 = c00;           \
    __m256i c50 = c00, c01 = c00, c11 = c00, c21 = c00, c31 = c00, c41 = c00, c51 = c00;        \
    const int32_t steps = kp / CONV_KSTEP;                                                      \
    for (int32_t kk = 0; kk < steps; ++kk) {                                                    \
      const __m256i w0 =                                                                        \
          _mm256_loadu_si256((const __m256i *)(b0 + (size_t)kk * (8 * CONV_KSTEP)));            \
      const __m256i w1 =                                                                        \
          NR2 ? _mm256_loadu_si256((const __m256i *)(b1 + (size_t)kk * (8 * CONV_KSTEP))) : w0; \
      C_ROW(0, NR2);                                                                            \
      C_ROW(1, NR2);                                                                            \
      C_ROW(2, NR2);                                                                            \
      C_ROW(3, NR2);                                                                            \
      C_ROW(4, NR2);                                                                            \
      C_ROW(5, NR2);                                                                            \
    }                                                                                           \
    acc[0][0] = c00, acc[1][0] = c10, acc[2][0] = c20, acc[3][0] = c30;                         \
    acc[4][0] = c40, acc[5][0] = c50, acc[0][1] = c01, acc[1][1] = c11;                         \
    acc[2][1] = c21, acc[3][1] = c31, acc[4][1] = c41, acc[5][1] = c51;                         \
  }

C_MICRO6(conv_micro6x2, 1)
C_MICRO6(conv_micro6x1, 0)

static inline __attribute__((always_inline)) void conv_micro(const conv_a_t *a, int32_t kp,
                                                             const conv_w_t *b0, const conv_w_t *b1,
                                                             int mr, int nr,
                                                             __m256i acc[CONV_MR][2]) {
  if (mr == CONV_MR) {
    if (nr > 1) {
      conv_micro6x2(a, kp, b0, b1, acc);
    } else {
      conv_micro6x1(a, kp, b0, b1, acc);
    }
    return;
  }
#pragma GCC unroll 6
  for (int i = 0; i < CONV_MR; ++i) {
    acc[i][0] = _mm256_setzero_si256();
    acc[i][1] = _mm256_setzero_si256();
  }
  const int32_t steps = kp / CONV_KSTEP;
  for (int32_t kk = 0; kk < steps; ++kk) {
    const __m256i w0 = _mm256_loadu_si256((const __m256i *)(b0 + (size_t)kk * (8 * CONV_KSTEP)));
    const __m256i w1 =
        nr > 1 ? _mm256_loadu_si256((const __m256i *)(b1 + (size_t)kk * (8 * CONV_KSTEP))) : w0;
#pragma GCC unroll 6
    for (int i = 0; i < CONV_MR; ++i) {
      if (i < mr) {
        const __m256i x = conv_bcast(a + (size_t)i * kp + (size_t)kk * CONV_KSTEP);
        acc[i][0] = conv_mac(acc[i][0], x, w0);
        if (nr > 1) {
          acc[i][1] = conv_mac(acc[i][1], x, w1);
        }
      }
    }
  }
}

#define CONV_BLOCK(MR, NR)                                                                \
  do {                                                                                    \
    __m256i acc[CONV_MR][2];                                                              \
    conv_micro(a, kp, w + (size_t)g * kp * 8, w + (size_t)(g + 1) * kp * 8, MR, NR, acc); \
    conv_epilogue(&ctx, g, MR, NR, acc, out);                                             \
  } while (0)

static void conv_tile(const conv_out_ctx_t *pctx, const conv_a_t *a, int32_t kp, const conv_w_t *w,
                      int32_t g0, int32_t g1, int mr, int8_t *const *out) {
  const conv_out_ctx_t ctx = *pctx;
  for (int32_t g = g0; g < g1; g += 2) {
    const int nr = g + 1 < g1 ? 2 : 1;
    switch (mr * 2 + nr - 1) {
      case 12 + 1:
        CONV_BLOCK(6, 2);
        break;
      case 12:
        CONV_BLOCK(6, 1);
        break;
      case 10 + 1:
        CONV_BLOCK(5, 2);
        break;
      case 10:
        CONV_BLOCK(5, 1);
        break;
      case 8 + 1:
        CONV_BLOCK(4, 2);
        break;
      case 8:
        CONV_BLOCK(4, 1);
        break;
      case 6 + 1:
        CONV_BLOCK(3, 2);
        break;
      case 6:
        CONV_BLOCK(3, 1);
        break;
      case 4 + 1:
        CONV_BLOCK(2, 2);
        break;
      case 4:
        CONV_BLOCK(2, 1);
        break;
      case 2 + 1:
        CONV_BLOCK(1, 2);
        break;
      default:
        CONV_BLOCK(1, 1);
        break;
    }
  }
}

static scout_status_t conv_run(const nn_conv_params_t *params, const nn_per_channel_quant_t *quant,
                               const nn_dims_t *id, const int8_t *input, const nn_dims_t *fd,
                               const int8_t *packed, const nn_dims_t *od, int8_t *output,
                               const nn_range_t *range, int pointwise) {
  conv_header_t h;
  memcpy(&h, packed, sizeof h);
  if (h.magic != CONV_MAGIC || h.n != fd->n || h.kh != fd->h || h.kw != fd->w || h.in_c != fd->c ||
      h.input_zp != params->input_zp) {
    return SCOUT_ERR_ARG;
  }
  const int32_t kp = h.kp;
  conv_out_ctx_t ctx;
  ctx.bias = (const int32_t *)(packed + sizeof(conv_header_t));
  ctx.quant = quant;
  ctx.n = h.n;
  ctx.ch_begin = range->ch_begin;
  ctx.ch_end = range->ch_end;
  ctx.zp = _mm_set1_epi16((int16_t)params->output_zp);
  ctx.lo = _mm_set1_epi16((int16_t)params->act.min);
  ctx.hi = _mm_set1_epi16((int16_t)params->act.max);
  ctx.zp2 = _mm256_set1_epi16((int16_t)params->output_zp);
  ctx.lo2 = _mm256_set1_epi16((int16_t)params->act.min);
  ctx.hi2 = _mm256_set1_epi16((int16_t)params->act.max);
  const conv_w_t *w = (const conv_w_t *)(packed + sizeof(conv_header_t) + (size_t)h.groups * 8 * 4);
  if (range->ch_begin >= range->ch_end || range->row_begin >= range->row_end) {
    return SCOUT_OK;
  }
  const int32_t gr0 = range->ch_begin / 8, gr1 = (range->ch_end + 7) / 8;
  conv_a_t a[CONV_MR * CONV_KMAX];
  conv_group_t grp[CONV_GMAX];
  int8_t *out[CONV_MR];
  const size_t in_image = (size_t)id->h * id->w * id->c;
  ctx.grp = grp;
  /* Output channels in chunks of CONV_GMAX groups (one chunk for every SSD-MobileNetV2 layer). */
  for (int32_t g0 = gr0; g0 < gr1; g0 += CONV_GMAX) {
    const int32_t g1 = g0 + CONV_GMAX < gr1 ? g0 + CONV_GMAX : gr1;
    ctx.g_first = g0;
    for (int32_t g = g0; g < g1; ++g) {
      const int32_t ob = g * 8, valid = h.n - ob < 8 ? h.n - ob : 8;
      grp[g - g0].bias = _mm256_loadu_si256((const __m256i *)(ctx.bias + ob));
      grp[g - g0].rq = x86_rq_make(x86_load_i32_partial(quant->multiplier + ob, valid),
                                   x86_load_i32_partial(quant->shift + ob, valid));
    }
    int mr = 0;
    for (int32_t b = 0; b < od->n; ++b) {
      const int8_t *in_b = input + (size_t)b * in_image;
      for (int32_t oy = range->row_begin; oy < range->row_end; ++oy) {
        for (int32_t ox = 0; ox < od->w; ++ox) {
          conv_a_t *row = a + (size_t)mr * kp;
          if (pointwise) {
            const int8_t *px =
                in_b +
                (((size_t)oy * params->stride_h) * id->w + (size_t)ox * params->stride_w) * id->c;
            FILL_ROW(row, px, h.k, kp);
          } else {
            im2col_row(row, params, id, in_b, &h, oy, ox);
          }
          out[mr] = output + (((size_t)b * od->h + oy) * od->w + ox) * h.n;
          if (++mr == CONV_MR) {
            conv_tile(&ctx, a, kp, w, g0, g1, mr, out);
            mr = 0;
          }
        }
      }
    }
    if (mr > 0) {
      conv_tile(&ctx, a, kp, w, g0, g1, mr, out);
    }
  }
  return SCOUT_OK;
}

#endif
