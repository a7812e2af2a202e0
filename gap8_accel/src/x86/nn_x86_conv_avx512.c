/* AVX-512 (512-bit, VNNI + BW) CONV_2D and 1x1 convolution: the GEMM of nn_x86_conv_vnni.c with
 * 16 output channels per register, and an epilogue that requantizes 16 lanes at a time,
 * narrows with saturating packs (two pixels x two groups at once) or vpmovsdb, and clamps the
 * bytes; partial channel ranges use masked stores.
 *
 * Built a second time with NN_Z_INT16 (nn_x86_conv_avx512bw.c) for AVX-512 BW CPUs without
 * VNNI: the same GEMM and epilogue on int16 pairs (x, not x + 128; padding zp) with vpmaddwd +
 * vpaddd instead of vpdpbusd, the weights as int16 pairs [group][k pair][lane][2]. */
#include <immintrin.h>
#include <string.h>

#include "nn/nn_conv1x1.h"
#include "nn/nn_conv2d.h"
#include "nn_x86.h"
#include "nn_x86_common.h"
#include "nn_x86_requant512.h"

#ifndef NN_Z_INT16
#define NN_Z_INT16 0
#endif
#if NN_Z_INT16
#define Z_MAGIC 0x59363858u /* "X86Y" */
#define Z_KSTEP 2           /* A elements per int32 lane */
#define Z_OFFSET 0          /* added to x (and to the zero point in the padding) */
#define Z_FN(name) nn_x86y_##name
typedef int16_t z_a_t; /* A row elements */
typedef int16_t z_w_t; /* packed weights */
/* acc += x0 w0 + x1 w1 per lane: vpdpwssd's sum, wrapping in 32 bits, without VNNI. */
#define Z_DOT(acc, x, w) _mm512_add_epi32(acc, _mm512_madd_epi16(x, w))
#else
#define Z_MAGIC 0x5A363858u /* "X86Z" */
#define Z_KSTEP 4
#define Z_OFFSET 128
#define Z_FN(name) nn_x86z_##name
typedef uint8_t z_a_t;
typedef int8_t z_w_t;
#define Z_DOT(acc, x, w) _mm512_dpbusd_epi32(acc, x, w)
#endif
/* One reduction step of a 16-channel group: 16 lanes x Z_KSTEP elements (64 bytes). */
#define Z_WSTEP (16 * Z_KSTEP)
#define Z_MR 8      /* output pixels per micro-tile */
#define Z_KMAX 4096 /* largest reduction depth kept on the stack */
#define Z_GMAX 64   /* groups of 16 channels whose constants are precomputed at a time */

typedef struct z_header {
  uint32_t magic;
  int32_t k;  /* kh * kw * in_c */
  int32_t kp; /* k rounded up to a multiple of Z_KSTEP */
  int32_t n;  /* output channels */
  int32_t groups;
  int32_t input_zp;
  int32_t kh, kw, in_c;
  int32_t reserved[7];
} z_header_t;

size_t Z_FN(conv_packed_size)(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                              const nn_dims_t *filter_dims, const nn_dims_t *output_dims) {
  if (params == NULL ||
      nn_conv2d_s8_prepare(params, input_dims, filter_dims, output_dims) != SCOUT_OK) {
    return 0;
  }
  const int64_t k = (int64_t)filter_dims->h * filter_dims->w * filter_dims->c;
  if (k > Z_KMAX) {
    return 0;
  }
  const int64_t kp = (k + Z_KSTEP - 1) & ~(int64_t)(Z_KSTEP - 1);
  const int64_t g = (filter_dims->n + 15) / 16;
  return sizeof(z_header_t) + (size_t)(g * 16 * 4) + (size_t)(g * kp * 16) * sizeof(z_w_t);
}

scout_status_t Z_FN(conv_pack)(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                               const nn_dims_t *filter_dims, const int8_t *filter,
                               const int32_t *bias, const nn_dims_t *output_dims, void *packed,
                               size_t packed_size) {
  const size_t need = Z_FN(conv_packed_size)(params, input_dims, filter_dims, output_dims);
  if (need == 0 || packed == NULL || filter == NULL || packed_size != need) {
    return SCOUT_ERR_ARG;
  }
  z_header_t h;
  memset(&h, 0, sizeof h);
  h.magic = Z_MAGIC;
  h.k = filter_dims->h * filter_dims->w * filter_dims->c;
  h.kp = (h.k + Z_KSTEP - 1) & ~(Z_KSTEP - 1);
  h.n = filter_dims->n;
  h.groups = (h.n + 15) / 16;
  h.input_zp = params->input_zp;
  h.kh = filter_dims->h;
  h.kw = filter_dims->w;
  h.in_c = filter_dims->c;
  memcpy(packed, &h, sizeof h);
  int32_t *pb = (int32_t *)((uint8_t *)packed + sizeof h);
  z_w_t *pw = (z_w_t *)((uint8_t *)packed + sizeof h + (size_t)h.groups * 16 * 4);
  for (int32_t oc = 0; oc < h.groups * 16; ++oc) {
    int64_t wsum = 0;
    const int32_t g = oc / 16, lane = oc % 16;
    for (int32_t kk = 0; kk < h.kp; ++kk) {
      const int32_t w = (oc < h.n && kk < h.k) ? filter[(size_t)oc * h.k + kk] : 0;
      wsum += w;
      /* [group][k step][lane][Z_KSTEP]: one 512-bit load gives 16 channels x Z_KSTEP taps. */
      pw[(((size_t)g * (h.kp / Z_KSTEP) + kk / Z_KSTEP) * 16 + lane) * Z_KSTEP + kk % Z_KSTEP] =
          (z_w_t)w;
    }
    const int64_t b = (oc < h.n && bias != NULL) ? bias[oc] : 0;
    /* x + Z_OFFSET is what the products see; the reference accumulates in int32, so wrap. */
    pb[oc] = (int32_t)(uint32_t)(uint64_t)(b - ((int64_t)params->input_zp + Z_OFFSET) * wsum);
  }
  return SCOUT_OK;
}

/* Bias and requantization constants of one group of 16 output channels. */
typedef struct z_group {
  __m512i bias;
  z_rq_t rq;
} z_group_t;

static void z_group_make(z_group_t *g, const int32_t *bias, const int32_t *mult,
                         const int32_t *shift, int32_t valid) {
  const __mmask16 m = (__mmask16)(valid >= 16 ? 0xFFFF : ((1u << valid) - 1u));
  g->bias = _mm512_loadu_si512(bias);
  g->rq = z_rq_make(_mm512_maskz_loadu_epi32(m, mult), _mm512_maskz_loadu_epi32(m, shift));
}

typedef struct z_ctx {
  const z_group_t *grp; /* constants of groups [g_first, ...) */
  int32_t g_first;
  int any_left;     /* some channel of the chunk shifts left */
  int zp_folded;    /* the output zero point is inside the rounding constants */
  int clamp;        /* the activation is narrower than int8 (else the saturating narrow clamps) */
  __m128i lo8, hi8; /* the clamp as int8 lanes */
  __m512i lo8z, hi8z;
  int32_t n, ch_begin, ch_end;
  __m512i zp, lo, hi;
} z_ctx_t;

/* Full 8-pixel tiles with named accumulators: GCC keeps them in registers without the copies it
 * inserts around an accumulator array in the loop. */
#define Z_ROW(i, NR2)                                                  \
  do {                                                                 \
    int32_t v_;                                                        \
    memcpy(&v_, a + (size_t)(i)*kp + (size_t)kk * Z_KSTEP, sizeof v_); \
    const __m512i x_ = _mm512_set1_epi32(v_);                          \
    c##i##0 = Z_DOT(c##i##0, x_, w0);                                  \
    if (NR2) {                                                         \
      c##i##1 = Z_DOT(c##i##1, x_, w1);                                \
    }                                                                  \
  } while (0)

#define Z_MAC8(NAME, NR2)                                                                       \
  static void NAME(const z_a_t *a, int32_t kp, const z_w_t *b0, const z_w_t *b1, __m512i bias0, \
                   __m512i bias1, __m512i acc[Z_MR][2]) {                                       \
    __m512i c00 = bias0, c10 = bias0, c20 = bias0, c30 = bias0;                                 \
    __m512i c40 = bias0, c50 = bias0, c60 = bias0, c70 = bias0;                                 \
    __m512i c01 = bias1, c11 = bias1, c21 = bias1, c31 = bias1;                                 \
    __m512i c41 = bias1, c51 = bias1, c61 = bias1, c71 = bias1;                                 \
    const int32_t quads = kp / Z_KSTEP;                                                         \
    for (int32_t kk = 0; kk < quads; ++kk) {                                                    \
      const __m512i w0 = _mm512_loadu_si512(b0 + (size_t)kk * Z_WSTEP);                         \
      const __m512i w1 = NR2 ? _mm512_loadu_si512(b1 + (size_t)kk * Z_WSTEP) : w0;              \
      Z_ROW(0, NR2);                                                                            \
      Z_ROW(1, NR2);                                                                            \
      Z_ROW(2, NR2);                                                                            \
      Z_ROW(3, NR2);                                                                            \
      Z_ROW(4, NR2);                                                                            \
      Z_ROW(5, NR2);                                                                            \
      Z_ROW(6, NR2);                                                                            \
      Z_ROW(7, NR2);                                                                            \
    }                                                                                           \
    acc[0][0] = c00, acc[1][0] = c10, acc[2][0] = c20, acc[3][0] = c30;                         \
    acc[4][0] = c40, acc[5][0] = c50, acc[6][0] = c60, acc[7][0] = c70;                         \
    acc[0][1] = c01, acc[1][1] = c11, acc[2][1] = c21, acc[3][1] = c31;                         \
    acc[4][1] = c41, acc[5][1] = c51, acc[6][1] = c61, acc[7][1] = c71;                         \
  }

Z_MAC8(z_mac8x2, 1)
Z_MAC8(z_mac8x1, 0)

static inline __attribute__((always_inline)) void z_block(const z_ctx_t *c, const z_a_t *a,
                                                          int32_t kp, const z_w_t *w, int32_t g,
                                                          int mr, int nr, int left,
                                                          int8_t *const *out) {
  __m512i acc[Z_MR][2];
  /* Accumulate onto the (folded) bias. */
  const __m512i bias0 = c->grp[g - c->g_first].bias;
  const __m512i bias1 = nr > 1 ? c->grp[g + 1 - c->g_first].bias : bias0;
#pragma GCC unroll 8
  for (int i = 0; i < Z_MR; ++i) {
    acc[i][0] = bias0;
    acc[i][1] = bias1;
  }
  const z_w_t *b0 = w + (size_t)g * kp * 16, *b1 = b0 + (size_t)kp * 16;
  const int32_t quads = mr == Z_MR ? 0 : kp / Z_KSTEP;
  if (mr == Z_MR) {
    if (nr > 1) {
      z_mac8x2(a, kp, b0, b1, bias0, bias1, acc);
    } else {
      z_mac8x1(a, kp, b0, b1, bias0, bias1, acc);
    }
  }
  for (int32_t kk = 0; kk < quads; ++kk) {
    const __m512i w0 = _mm512_loadu_si512(b0 + (size_t)kk * Z_WSTEP);
    const __m512i w1 = nr > 1 ? _mm512_loadu_si512(b1 + (size_t)kk * Z_WSTEP) : w0;
#pragma GCC unroll 8
    for (int i = 0; i < Z_MR; ++i) {
      if (i < mr) {
        int32_t v;
        memcpy(&v, a + (size_t)i * kp + (size_t)kk * Z_KSTEP, sizeof v);
        const __m512i x = _mm512_set1_epi32(v);
        acc[i][0] = Z_DOT(acc[i][0], x, w0);
        if (nr > 1) {
          acc[i][1] = Z_DOT(acc[i][1], x, w1);
        }
      }
    }
  }
  __mmask16 msk[2] = {0, 0};
  for (int j = 0; j < nr; ++j) {
    const int32_t base = (g + j) * 16;
    int32_t lo = c->ch_begin > base ? c->ch_begin - base : 0;
    int32_t hi = c->ch_end < base + 16 ? c->ch_end - base : 16;
    if (hi > c->n - base) {
      hi = c->n - base;
    }
    msk[j] = hi <= lo ? 0 : (__mmask16)(((1u << hi) - 1u) & ~((1u << lo) - 1u));
  }
  if (nr > 1) {
    /* Two pixels x 32 channels narrowed together: the in-lane packs leave dword 4k + q holding
     * channels 4k..4k+3 of (group, pixel) q = (0, a), (1, a), (0, b), (1, b); one dword permute
     * puts pixel a's 32 bytes in the low half and pixel b's in the high half. Saturating to
     * int16 and then to int8 is the int8 saturation. */
    const __m512i idx = _mm512_setr_epi32(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15);
    const __mmask32 m2 = (__mmask32)msk[0] | ((__mmask32)msk[1] << 16);
    const z_group_t *r0 = c->grp + (g - c->g_first), *r1 = r0 + 1;
    int8_t *const *o = out;
#pragma GCC unroll 4
    for (int i = 0; i < Z_MR; i += 2) {
      if (i < mr) {
        __m512i p0 = z_mbqm(acc[i][0], &r0->rq, left), p1 = z_mbqm(acc[i][1], &r1->rq, left);
        __m512i q0 = p0, q1 = p1;
        if (i + 1 < mr) {
          q0 = z_mbqm(acc[i + 1][0], &r0->rq, left);
          q1 = z_mbqm(acc[i + 1][1], &r1->rq, left);
        }
        if (!c->zp_folded) {
          p0 = _mm512_add_epi32(p0, c->zp), p1 = _mm512_add_epi32(p1, c->zp);
          q0 = _mm512_add_epi32(q0, c->zp), q1 = _mm512_add_epi32(q1, c->zp);
        }
        __m512i z = _mm512_packs_epi16(_mm512_packs_epi32(p0, p1), _mm512_packs_epi32(q0, q1));
        z = _mm512_permutexvar_epi32(idx, z);
        if (c->clamp) {
          z = _mm512_min_epi8(_mm512_max_epi8(z, c->lo8z), c->hi8z);
        }
        _mm256_mask_storeu_epi8(o[i] + (size_t)g * 16, m2, _mm512_castsi512_si256(z));
        if (i + 1 < mr) {
          _mm256_mask_storeu_epi8(o[i + 1] + (size_t)g * 16, m2, _mm512_extracti64x4_epi64(z, 1));
        }
      }
    }
    return;
  }
  /* One group: four pixels narrowed together, the same packs and permute with pixel q's 16 bytes
   * in 128-bit lane q. */
  const __m512i idx = _mm512_setr_epi32(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15);
  const z_group_t *r = c->grp + (g - c->g_first);
  const __mmask16 m = msk[0];
#pragma GCC unroll 2
  for (int i = 0; i < Z_MR; i += 4) {
    if (i < mr) {
      __m512i v[4];
#pragma GCC unroll 4
      for (int q = 0; q < 4; ++q) {
        v[q] = i + q < mr ? z_mbqm(acc[i + q][0], &r->rq, left) : v[0];
        if (!c->zp_folded) {
          v[q] = _mm512_add_epi32(v[q], c->zp);
        }
      }
      __m512i z =
          _mm512_packs_epi16(_mm512_packs_epi32(v[0], v[1]), _mm512_packs_epi32(v[2], v[3]));
      z = _mm512_permutexvar_epi32(idx, z);
      if (c->clamp) {
        z = _mm512_min_epi8(_mm512_max_epi8(z, c->lo8z), c->hi8z);
      }
      _mm_mask_storeu_epi8(out[i] + (size_t)g * 16, m, _mm512_castsi512_si128(z));
      if (i + 1 < mr) {
        _mm_mask_storeu_epi8(out[i + 1] + (size_t)g * 16, m, _mm512_extracti32x4_epi32(z, 1));
      }
      if (i + 2 < mr) {
        _mm_mask_storeu_epi8(out[i + 2] + (size_t)g * 16, m, _mm512_extracti32x4_epi32(z, 2));
      }
      if (i + 3 < mr) {
        _mm_mask_storeu_epi8(out[i + 3] + (size_t)g * 16, m, _mm512_extracti32x4_epi32(z, 3));
      }
    }
  }
}

#define Z_BLOCK(MR, NR)                        \
  do {                                         \
    if (c->any_left) {                         \
      z_block(c, a, kp, w, g, MR, NR, 1, out); \
    } else {                                   \
      z_block(c, a, kp, w, g, MR, NR, 0, out); \
    }                                          \
  } while (0)

static void z_tile(const z_ctx_t *c, const z_a_t *a, int32_t kp, const z_w_t *w, int32_t g0,
                   int32_t g1, int mr, int8_t *const *out) {
  for (int32_t g = g0; g < g1; g += 2) {
    const int nr = g + 1 < g1 ? 2 : 1;
    switch (mr * 2 + nr - 1) {
      case 16 + 1:
        Z_BLOCK(8, 2);
        break;
      case 16:
        Z_BLOCK(8, 1);
        break;
      case 14 + 1:
        Z_BLOCK(7, 2);
        break;
      case 14:
        Z_BLOCK(7, 1);
        break;
      case 12 + 1:
        Z_BLOCK(6, 2);
        break;
      case 12:
        Z_BLOCK(6, 1);
        break;
      case 10 + 1:
        Z_BLOCK(5, 2);
        break;
      case 10:
        Z_BLOCK(5, 1);
        break;
      case 8 + 1:
        Z_BLOCK(4, 2);
        break;
      case 8:
        Z_BLOCK(4, 1);
        break;
      case 6 + 1:
        Z_BLOCK(3, 2);
        break;
      case 6:
        Z_BLOCK(3, 1);
        break;
      case 4 + 1:
        Z_BLOCK(2, 2);
        break;
      case 4:
        Z_BLOCK(2, 1);
        break;
      case 2 + 1:
        Z_BLOCK(1, 2);
        break;
      default:
        Z_BLOCK(1, 1);
        break;
    }
  }
}

#if NN_Z_INT16
/* x widened to int16. */
static void z_offset_row(int16_t *dst, const int8_t *src, int32_t count) {
  int32_t i = 0;
  for (; i + 32 <= count; i += 32) {
    _mm512_storeu_si512(dst + i,
                        _mm512_cvtepi8_epi16(_mm256_loadu_si256((const __m256i *)(src + i))));
  }
  if (i < count) {
    const __mmask32 m = (__mmask32)(0xFFFFFFFFu >> (32 - (count - i)));
    _mm512_mask_storeu_epi16(dst + i, m, _mm512_cvtepi8_epi16(_mm256_maskz_loadu_epi8(m, src + i)));
  }
}

/* count A elements of value v (the padding: x = zp). */
static void z_fill(int16_t *dst, int32_t v, size_t count) {
  for (size_t i = 0; i < count; ++i) {
    dst[i] = (int16_t)v;
  }
}
#else
/* count A elements of value v (the padding: x + 128 = zp + 128). */
static void z_fill(uint8_t *dst, int32_t v, size_t count) {
  memset(dst, (uint8_t)v, count);
}

/* x + 128 as unsigned bytes, then zeros up to kp. */
static void z_offset_row(uint8_t *dst, const int8_t *src, int32_t count) {
  int32_t i = 0;
  const __m512i bias = _mm512_set1_epi8((char)0x80);
  for (; i + 64 <= count; i += 64) {
    _mm512_storeu_si512(dst + i, _mm512_xor_si512(_mm512_loadu_si512(src + i), bias));
  }
  if (i < count) {
    const __mmask64 m = (__mmask64)((~0ull) >> (64 - (count - i)));
    _mm512_mask_storeu_epi8(dst + i, m,
                            _mm512_xor_si512(_mm512_maskz_loadu_epi8(m, src + i), bias));
  }
}
#endif

static void z_im2col_row(z_a_t *dst, const nn_conv_params_t *p, const nn_dims_t *id,
                         const int8_t *in_b, const z_header_t *h, int32_t oy, int32_t ox) {
  const int32_t c = h->in_c;
  const int32_t y0 = oy * p->stride_h - p->pad_top, x0 = ox * p->stride_w - p->pad_left;
  z_a_t *d = dst;
  for (int32_t ky = 0; ky < h->kh; ++ky) {
    const int32_t y = y0 + ky * p->dilation_h;
    if (y >= 0 && y < id->h && p->dilation_w == 1 && x0 >= 0 && x0 + h->kw <= id->w) {
      /* The whole filter row lies in the image: one contiguous run of kw * c bytes. */
      z_offset_row(d, in_b + ((size_t)y * id->w + x0) * c, h->kw * c);
      d += (size_t)h->kw * c;
      continue;
    }
    for (int32_t kx = 0; kx < h->kw; ++kx, d += c) {
      const int32_t x = x0 + kx * p->dilation_w;
      if (y < 0 || y >= id->h || x < 0 || x >= id->w) {
        z_fill(d, p->input_zp + Z_OFFSET, (size_t)c);
      } else {
        z_offset_row(d, in_b + ((size_t)y * id->w + x) * c, c);
      }
    }
  }
}

/* Small-depth convolutions (the first layer: 3 channels): each input row once as x + Z_OFFSET
 * with zp + Z_OFFSET in the padding columns, so that an A row is kh copies of kw * c <= 16
 * elements. */
#define Z_ROWS_ELEMS (16 * 1024)

typedef struct z_rows {
  int32_t cols;   /* padded columns: (out_w - 1) * stride_w + kw */
  int32_t pitch;  /* elements per cached row (with slack for 16-element copies) */
  int32_t tag[8]; /* input row held by each slot */
  z_a_t buf[Z_ROWS_ELEMS];
} z_rows_t;

static int z_rows_fit(const nn_conv_params_t *p, const nn_dims_t *od, const z_header_t *h,
                      int32_t *cols, int32_t *pitch) {
  *cols = (od->w - 1) * p->stride_w + (h->kw - 1) * p->dilation_w + 1;
  *pitch = (*cols * h->in_c + 16 + 15) & ~15;
  return p->dilation_h == 1 && p->dilation_w == 1 && h->kh <= 8 && h->kw * h->in_c <= 16 &&
         (int64_t)*pitch * h->kh <= Z_ROWS_ELEMS;
}

static const z_a_t *z_row(z_rows_t *r, const nn_conv_params_t *p, const nn_dims_t *id,
                          const int8_t *in_b, const z_header_t *h, int32_t y) {
  const int32_t slot = (int32_t)((uint32_t)(y + 8 * h->kh) % (uint32_t)h->kh);
  z_a_t *d = r->buf + (size_t)slot * r->pitch;
  if (r->tag[slot] != y) {
    const int32_t pad = p->input_zp + Z_OFFSET;
    const int32_t c = h->in_c;
    z_fill(d, pad, (size_t)r->pitch);
    if (y >= 0 && y < id->h) {
      const int32_t x_begin = p->pad_left, x_end = p->pad_left + id->w;
      const int32_t c0 = x_begin, c1 = x_end < r->cols ? x_end : r->cols;
      if (c1 > c0) {
        z_offset_row(d + (size_t)c0 * c, in_b + (size_t)y * id->w * c, (c1 - c0) * c);
      }
    }
    r->tag[slot] = y;
  }
  return d;
}

/* One A row from the cached rows of the current output row (rowp[ky], fetched once per row). */
static inline void z_im2col_rows(z_a_t *dst, const z_a_t *const *rowp, int32_t kh, int32_t run,
                                 size_t col) {
  for (int32_t ky = 0; ky < kh; ++ky) {
    /* 16 elements at once: the row has slack and the A row is followed by the next one (or the
     * end of the tile buffer), both rewritten afterwards. */
#if NN_Z_INT16
    _mm256_storeu_si256((__m256i *)(dst + (size_t)ky * run),
                        _mm256_loadu_si256((const __m256i *)(rowp[ky] + col)));
#else
    _mm_storeu_si128((__m128i *)(dst + (size_t)ky * run),
                     _mm_loadu_si128((const __m128i *)(rowp[ky] + col)));
#endif
  }
}

static scout_status_t z_run(const nn_conv_params_t *params, const nn_per_channel_quant_t *quant,
                            const nn_dims_t *id, const int8_t *input, const nn_dims_t *fd,
                            const int8_t *packed, const nn_dims_t *od, int8_t *output,
                            const nn_range_t *range, int pointwise) {
  z_header_t h;
  memcpy(&h, packed, sizeof h);
  if (h.magic != Z_MAGIC || h.n != fd->n || h.kh != fd->h || h.kw != fd->w || h.in_c != fd->c ||
      h.input_zp != params->input_zp) {
    return SCOUT_ERR_ARG;
  }
  if (range->ch_begin >= range->ch_end || range->row_begin >= range->row_end) {
    return SCOUT_OK;
  }
  const int32_t kp = h.kp;
  const int32_t *pbias = (const int32_t *)(packed + sizeof h);
  const z_w_t *w = (const z_w_t *)(const void *)(packed + sizeof h + (size_t)h.groups * 16 * 4);
  z_ctx_t ctx;
  z_ctx_t *c = &ctx;
  z_group_t grp[Z_GMAX];
  ctx.grp = grp;
  ctx.n = h.n;
  ctx.ch_begin = range->ch_begin;
  ctx.ch_end = range->ch_end;
  ctx.zp = _mm512_set1_epi32(params->output_zp);
  ctx.clamp = params->act.min > -128 || params->act.max < 127;
  ctx.lo8 = _mm_set1_epi8((char)params->act.min);
  ctx.hi8 = _mm_set1_epi8((char)params->act.max);
  ctx.lo8z = _mm512_set1_epi8((char)params->act.min);
  ctx.hi8z = _mm512_set1_epi8((char)params->act.max);
  ctx.lo = _mm512_set1_epi32(params->act.min);
  ctx.hi = _mm512_set1_epi32(params->act.max);
  z_a_t a[Z_MR * Z_KMAX + 16];
  int8_t *out[Z_MR];
  const size_t in_image = (size_t)id->h * id->w * id->c;
  const int32_t gr0 = range->ch_begin / 16, gr1 = (range->ch_end + 15) / 16;
  z_rows_t rows;
  const int use_rows = !pointwise && z_rows_fit(params, od, &h, &rows.cols, &rows.pitch);
  for (int32_t g0 = gr0; g0 < gr1; g0 += Z_GMAX) {
    const int32_t g1 = g0 + Z_GMAX < gr1 ? g0 + Z_GMAX : gr1;
    ctx.g_first = g0;
    ctx.any_left = 0;
    int max_right = 0;
    for (int32_t g = g0; g < g1; ++g) {
      const int32_t ob = g * 16;
      z_group_make(&grp[g - g0], pbias + ob, quant->multiplier + ob, quant->shift + ob, h.n - ob);
      ctx.any_left |= grp[g - g0].rq.any_left;
      max_right = grp[g - g0].rq.max_right > max_right ? grp[g - g0].rq.max_right : max_right;
    }
    ctx.zp_folded = max_right <= 22;
    for (int32_t g = g0; ctx.zp_folded && g < g1; ++g) {
      z_rq_fold_zp(&grp[g - g0].rq, params->output_zp);
    }
    int mr = 0;
    for (int32_t b = 0; b < od->n; ++b) {
      const int8_t *in_b = input + (size_t)b * in_image;
      for (int k = 0; k < 8; ++k) {
        rows.tag[k] = INT32_MIN;
      }
      for (int32_t oy = range->row_begin; oy < range->row_end; ++oy) {
        const z_a_t *rowp[8];
        if (use_rows) {
          for (int32_t ky = 0; ky < h.kh; ++ky) {
            rowp[ky] =
                z_row(&rows, params, id, in_b, &h, oy * params->stride_h - params->pad_top + ky);
          }
        }
        for (int32_t ox = 0; ox < od->w; ++ox) {
          z_a_t *row = a + (size_t)mr * kp;
          if (pointwise) {
            z_offset_row(
                row,
                in_b + (((size_t)oy * params->stride_h) * id->w + (size_t)ox * params->stride_w) *
                           id->c,
                h.k);
          } else if (use_rows) {
            z_im2col_rows(row, rowp, h.kh, h.kw * h.in_c, (size_t)ox * params->stride_w * h.in_c);
          } else {
            z_im2col_row(row, params, id, in_b, &h, oy, ox);
          }
          for (int32_t i = h.k; i < kp; ++i) {
            row[i] = 0;
          }
          out[mr] = output + (((size_t)b * od->h + oy) * od->w + ox) * h.n;
          if (++mr == Z_MR) {
            z_tile(c, a, kp, w, g0, g1, mr, out);
            mr = 0;
          }
        }
      }
    }
    if (mr > 0) {
      z_tile(c, a, kp, w, g0, g1, mr, out);
    }
  }
  return SCOUT_OK;
}

scout_status_t Z_FN(conv1x1_s8_range)(const nn_conv_params_t *params,
                                      const nn_per_channel_quant_t *quant,
                                      const nn_dims_t *input_dims, const int8_t *input,
                                      const nn_dims_t *filter_dims, const int8_t *filter,
                                      const int32_t *bias, const nn_dims_t *output_dims,
                                      int8_t *output, const nn_range_t *range,
                                      const nn_scratch_t *scratch) {
  return x86_conv_entry(1, Z_FN(conv_packed_size), z_run, params, quant, input_dims, input,
                        filter_dims, filter, bias, output_dims, output, range, scratch);
}

scout_status_t Z_FN(conv2d_s8_range)(const nn_conv_params_t *params,
                                     const nn_per_channel_quant_t *quant,
                                     const nn_dims_t *input_dims, const int8_t *input,
                                     const nn_dims_t *filter_dims, const int8_t *filter,
                                     const int32_t *bias, const nn_dims_t *output_dims,
                                     int8_t *output, const nn_range_t *range,
                                     const nn_scratch_t *scratch) {
  return x86_conv_entry(0, Z_FN(conv_packed_size), z_run, params, quant, input_dims, input,
                        filter_dims, filter, bias, output_dims, output, range, scratch);
}
