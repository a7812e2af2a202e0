/* AVX2 3x3 depthwise convolution (multiplier 1, no dilation), channels vectorised: two taps of
 * 16 channels are interleaved in int16 so that _mm256_madd_epi16 adds both products into one
 * int32 lane per channel. Out-of-image taps read a row of input zero points, which contributes
 * w * (zp - zp) = 0, exactly the reference's skipped tap. */
#include <immintrin.h>
#include <string.h>

#include "nn/nn_depthwise_conv2d.h"
#include "nn_x86.h"
#include "nn_x86_common.h"
#include "nn_x86_requant.h"
#include "scout/qmath.h"

#ifndef NN_DW_AVX512
#define NN_DW_AVX512 0
#endif
#ifndef NN_DW_NO_VNNI
#define NN_DW_NO_VNNI 0
#endif
#if NN_DW_AVX512
#include "nn_x86_requant512.h"
#if NN_DW_NO_VNNI
#define DW_DPWSSD(acc, x, w) _mm512_add_epi32(acc, _mm512_madd_epi16(x, w))
#else
#define DW_DPWSSD(acc, x, w) _mm512_dpwssd_epi32(acc, x, w)
#endif
#endif

#define DW_MAGIC 0x57443858u /* "X8DW" */
#define DW_CMAX 4096         /* channels of the zero-point row kept on the stack */
#define DW_PAIRS 5           /* 9 taps as 5 pairs, the last one with a zero weight */

typedef struct dw_header {
  uint32_t magic;
  int32_t c;
  int32_t g16;  /* whole groups of 16 channels */
  int32_t has8; /* one more group of 8 channels at g16 * 16 */
  int32_t reserved[4];
} dw_header_t;

static int dw_supported(const nn_conv_params_t *p, const nn_dims_t *id, const nn_dims_t *fd,
                        const nn_dims_t *od) {
  return p != NULL && nn_depthwise_conv2d_s8_prepare(p, id, fd, od) == SCOUT_OK && fd->h == 3 &&
         fd->w == 3 && id->c == od->c && p->dilation_h == 1 && p->dilation_w == 1 &&
         od->c <= DW_CMAX;
}

static size_t dw_w16_bytes(int32_t g16) {
  return (size_t)g16 * DW_PAIRS * 2 * 16 * sizeof(int16_t);
}

static size_t dw_w8_bytes(int32_t has8) {
  return (size_t)has8 * DW_PAIRS * 2 * 8 * sizeof(int16_t);
}

#if !NN_DW_AVX512 /* one definition, in the AVX2 translation unit */
size_t nn_x86_depthwise_packed_size(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                    const nn_dims_t *filter_dims, const nn_dims_t *output_dims) {
  if (!dw_supported(params, input_dims, filter_dims, output_dims)) {
    return 0;
  }
  const int32_t c = output_dims->c, g16 = c / 16, has8 = (c - g16 * 16) >= 8;
  return sizeof(dw_header_t) + dw_w16_bytes(g16) + dw_w8_bytes(has8) + (size_t)9 * c;
}

static int16_t tap_w(const int8_t *filter, int32_t c, int32_t tap, int32_t ch) {
  return tap < 9 ? filter[(size_t)tap * c + ch] : 0;
}

scout_status_t nn_x86_depthwise_pack(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                     const nn_dims_t *filter_dims, const int8_t *filter,
                                     const int32_t *bias, const nn_dims_t *output_dims,
                                     void *packed, size_t packed_size) {
  (void)bias;
  const size_t need = nn_x86_depthwise_packed_size(params, input_dims, filter_dims, output_dims);
  if (need == 0 || packed == NULL || filter == NULL || packed_size != need) {
    return SCOUT_ERR_ARG;
  }
  dw_header_t h;
  memset(&h, 0, sizeof h);
  h.magic = DW_MAGIC;
  h.c = output_dims->c;
  h.g16 = h.c / 16;
  h.has8 = (h.c - h.g16 * 16) >= 8;
  uint8_t *base = packed;
  memcpy(base, &h, sizeof h);
  int16_t *w16 = (int16_t *)(base + sizeof h);
  /* Lane layout of _mm256_unpack{lo,hi}_epi16 on (tap 2p, tap 2p+1): per 128-bit lane L the
   * low half holds channels L*8+0..3, the high half L*8+4..7, each as (w[2p], w[2p+1]). */
  for (int32_t g = 0; g < h.g16; ++g) {
    for (int32_t p = 0; p < DW_PAIRS; ++p) {
      for (int32_t half = 0; half < 2; ++half) {
        int16_t *d = w16 + (((size_t)g * DW_PAIRS + p) * 2 + half) * 16;
        for (int32_t lane = 0; lane < 2; ++lane) {
          for (int32_t j = 0; j < 4; ++j) {
            const int32_t ch = g * 16 + lane * 8 + half * 4 + j;
            d[lane * 8 + 2 * j] = tap_w(filter, h.c, 2 * p, ch);
            d[lane * 8 + 2 * j + 1] = tap_w(filter, h.c, 2 * p + 1, ch);
          }
        }
      }
    }
  }
  int16_t *w8 = (int16_t *)(base + sizeof h + dw_w16_bytes(h.g16));
  for (int32_t g = 0; g < h.has8; ++g) {
    for (int32_t p = 0; p < DW_PAIRS; ++p) {
      for (int32_t half = 0; half < 2; ++half) {
        int16_t *d = w8 + ((size_t)p * 2 + half) * 8;
        for (int32_t j = 0; j < 4; ++j) {
          const int32_t ch = h.g16 * 16 + half * 4 + j;
          d[2 * j] = tap_w(filter, h.c, 2 * p, ch);
          d[2 * j + 1] = tap_w(filter, h.c, 2 * p + 1, ch);
        }
      }
    }
  }
  memcpy(base + sizeof h + dw_w16_bytes(h.g16) + dw_w8_bytes(h.has8), filter, (size_t)9 * h.c);
  return SCOUT_OK;
}

#endif

typedef struct dw_ctx {
  const int32_t *bias;
  const nn_per_channel_quant_t *q;
  const nn_conv_params_t *p;
  __m256i zp_in16;
  __m128i zp_in8, zp_out, lo, hi;
} dw_ctx_t;

static inline __m256i bias8(const int32_t *bias, int32_t ch) {
  return bias != NULL ? _mm256_loadu_si256((const __m256i *)(bias + ch)) : _mm256_setzero_si256();
}

static inline __m128i clamp16(const dw_ctx_t *c, __m128i v) {
  return _mm_min_epi16(_mm_max_epi16(_mm_adds_epi16(v, c->zp_out), c->lo), c->hi);
}

static inline void dw16(const dw_ctx_t *c, const int8_t *const *tap, const int16_t *w, int32_t ch,
                        int8_t *dst) {
  __m256i acc_lo = _mm256_setzero_si256(), acc_hi = _mm256_setzero_si256();
#pragma GCC unroll 5
  for (int p = 0; p < DW_PAIRS; ++p) {
    const __m256i xa = _mm256_sub_epi16(
        _mm256_cvtepi8_epi16(_mm_loadu_si128((const __m128i *)(tap[2 * p] + ch))), c->zp_in16);
    const __m256i xb =
        2 * p + 1 < 9
            ? _mm256_sub_epi16(
                  _mm256_cvtepi8_epi16(_mm_loadu_si128((const __m128i *)(tap[2 * p + 1] + ch))),
                  c->zp_in16)
            : _mm256_setzero_si256();
    const __m256i wl = _mm256_loadu_si256((const __m256i *)(w + (size_t)p * 32));
    const __m256i wh = _mm256_loadu_si256((const __m256i *)(w + (size_t)p * 32 + 16));
    acc_lo = _mm256_add_epi32(acc_lo, _mm256_madd_epi16(_mm256_unpacklo_epi16(xa, xb), wl));
    acc_hi = _mm256_add_epi32(acc_hi, _mm256_madd_epi16(_mm256_unpackhi_epi16(xa, xb), wh));
  }
  /* acc_lo holds channels 0-3 and 8-11, acc_hi 4-7 and 12-15: permute the per-channel terms. */
  const __m256i b0 = bias8(c->bias, ch), b1 = bias8(c->bias, ch + 8);
  const __m256i m0 = _mm256_loadu_si256((const __m256i *)(c->q->multiplier + ch));
  const __m256i m1 = _mm256_loadu_si256((const __m256i *)(c->q->multiplier + ch + 8));
  const __m256i s0 = _mm256_loadu_si256((const __m256i *)(c->q->shift + ch));
  const __m256i s1 = _mm256_loadu_si256((const __m256i *)(c->q->shift + ch + 8));
  const x86_rq_t rl =
      x86_rq_make(_mm256_permute2x128_si256(m0, m1, 0x20), _mm256_permute2x128_si256(s0, s1, 0x20));
  const x86_rq_t rh =
      x86_rq_make(_mm256_permute2x128_si256(m0, m1, 0x31), _mm256_permute2x128_si256(s0, s1, 0x31));
  const __m256i vl =
      x86_mbqm(_mm256_add_epi32(acc_lo, _mm256_permute2x128_si256(b0, b1, 0x20)), &rl);
  const __m256i vh =
      x86_mbqm(_mm256_add_epi32(acc_hi, _mm256_permute2x128_si256(b0, b1, 0x31)), &rh);
  const __m256i v = _mm256_packs_epi32(vl, vh);
  const __m128i l = clamp16(c, _mm256_castsi256_si128(v));
  const __m128i h = clamp16(c, _mm256_extracti128_si256(v, 1));
  _mm_storeu_si128((__m128i *)(dst + ch), _mm_packs_epi16(l, h));
}

static inline void dw8(const dw_ctx_t *c, const int8_t *const *tap, const int16_t *w, int32_t ch,
                       int8_t *dst) {
  __m128i acc_lo = _mm_setzero_si128(), acc_hi = _mm_setzero_si128();
  for (int p = 0; p < DW_PAIRS; ++p) {
    const __m128i xa = _mm_sub_epi16(
        _mm_cvtepi8_epi16(_mm_loadl_epi64((const __m128i *)(tap[2 * p] + ch))), c->zp_in8);
    const __m128i xb = 2 * p + 1 < 9 ? _mm_sub_epi16(_mm_cvtepi8_epi16(_mm_loadl_epi64(
                                                         (const __m128i *)(tap[2 * p + 1] + ch))),
                                                     c->zp_in8)
                                     : _mm_setzero_si128();
    const __m128i wl = _mm_loadu_si128((const __m128i *)(w + (size_t)p * 16));
    const __m128i wh = _mm_loadu_si128((const __m128i *)(w + (size_t)p * 16 + 8));
    acc_lo = _mm_add_epi32(acc_lo, _mm_madd_epi16(_mm_unpacklo_epi16(xa, xb), wl));
    acc_hi = _mm_add_epi32(acc_hi, _mm_madd_epi16(_mm_unpackhi_epi16(xa, xb), wh));
  }
  const __m256i acc = _mm256_set_m128i(acc_hi, acc_lo);
  const x86_rq_t r = x86_rq_make(_mm256_loadu_si256((const __m256i *)(c->q->multiplier + ch)),
                                 _mm256_loadu_si256((const __m256i *)(c->q->shift + ch)));
  const __m256i v = x86_mbqm(_mm256_add_epi32(acc, bias8(c->bias, ch)), &r);
  const __m128i l =
      clamp16(c, _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1)));
  _mm_storel_epi64((__m128i *)(dst + ch), _mm_packs_epi16(l, l));
}

static inline void dw1(const dw_ctx_t *c, const int8_t *const *tap, const int8_t *raw, int32_t nch,
                       int32_t ch, int8_t *dst) {
  int32_t acc = 0;
  for (int t = 0; t < 9; ++t) {
    acc += (int32_t)raw[(size_t)t * nch + ch] * ((int32_t)tap[t][ch] - c->p->input_zp);
  }
  if (c->bias != NULL) {
    acc += c->bias[ch];
  }
  int32_t v =
      qmath_multiply_by_quantized_multiplier(acc, c->q->multiplier[ch], (int)c->q->shift[ch]);
  v += c->p->output_zp;
  dst[ch] = (int8_t)qmath_clamp_i32(v, c->p->act.min, c->p->act.max);
}

/* Row-buffer path: each input row once as (x - zp) in int16, zero outside the image (so the
 * borders need no special case), columns shifted by pad_left. */
#define DW_ROWBUF_ELEMS (64 * 1024) /* int16 elements for the 3 cached rows (128 KB of stack) */

static void dw_widen_row(int16_t *dst, const int8_t *src, int32_t in_w, int32_t c, int32_t pad_left,
                         int32_t cols, int32_t zp) {
  const __m256i vzp = _mm256_set1_epi16((int16_t)zp);
  for (int32_t col = 0; col < cols; ++col) {
    const int32_t x = col - pad_left;
    int16_t *d = dst + (size_t)col * c;
    if (src == NULL || x < 0 || x >= in_w) {
      memset(d, 0, (size_t)c * sizeof(int16_t));
      continue;
    }
    const int8_t *sp = src + (size_t)x * c;
    int32_t ch = 0;
#if NN_DW_AVX512
    const __m512i vzp512 = _mm512_set1_epi16((int16_t)zp);
    for (; ch + 32 <= c; ch += 32) {
      _mm512_storeu_si512(
          d + ch,
          _mm512_sub_epi16(_mm512_cvtepi8_epi16(_mm256_loadu_si256((const __m256i *)(sp + ch))),
                           vzp512));
    }
#endif
    for (; ch + 16 <= c; ch += 16) {
      _mm256_storeu_si256(
          (__m256i *)(d + ch),
          _mm256_sub_epi16(_mm256_cvtepi8_epi16(_mm_loadu_si128((const __m128i *)(sp + ch))), vzp));
    }
    for (; ch < c; ++ch) {
      d[ch] = (int16_t)(sp[ch] - zp);
    }
  }
}

/* Requantization constants of one 16-channel group in the lo/hi lane order of the taps. */
typedef struct dw_group_rq {
  x86_rq_t lo, hi;
  __m256i bias_lo, bias_hi;
} dw_group_rq_t;

static void dw_group_rq(const dw_ctx_t *c, int32_t ch, dw_group_rq_t *g) {
  const __m256i b0 = bias8(c->bias, ch), b1 = bias8(c->bias, ch + 8);
  const __m256i m0 = _mm256_loadu_si256((const __m256i *)(c->q->multiplier + ch));
  const __m256i m1 = _mm256_loadu_si256((const __m256i *)(c->q->multiplier + ch + 8));
  const __m256i s0 = _mm256_loadu_si256((const __m256i *)(c->q->shift + ch));
  const __m256i s1 = _mm256_loadu_si256((const __m256i *)(c->q->shift + ch + 8));
  g->lo =
      x86_rq_make(_mm256_permute2x128_si256(m0, m1, 0x20), _mm256_permute2x128_si256(s0, s1, 0x20));
  g->hi =
      x86_rq_make(_mm256_permute2x128_si256(m0, m1, 0x31), _mm256_permute2x128_si256(s0, s1, 0x31));
  g->bias_lo = _mm256_permute2x128_si256(b0, b1, 0x20);
  g->bias_hi = _mm256_permute2x128_si256(b0, b1, 0x31);
}

/* One output row, one 16-channel group, every column. */
static void dw16_row(const dw_ctx_t *c, const int16_t *const *rows, int32_t nch, int32_t stride,
                     int32_t out_w, const int16_t *w, int32_t ch, int8_t *out_row) {
  dw_group_rq_t g;
  dw_group_rq(c, ch, &g);
  __m256i wl[DW_PAIRS], wh[DW_PAIRS];
  for (int p = 0; p < DW_PAIRS; ++p) {
    wl[p] = _mm256_loadu_si256((const __m256i *)(w + (size_t)p * 32));
    wh[p] = _mm256_loadu_si256((const __m256i *)(w + (size_t)p * 32 + 16));
  }
  for (int32_t ox = 0; ox < out_w; ++ox) {
    const size_t col = (size_t)ox * stride * nch + ch;
    __m256i acc_lo = g.bias_lo, acc_hi = g.bias_hi;
#pragma GCC unroll 5
    for (int p = 0; p < DW_PAIRS; ++p) {
      const int ta = 2 * p, tb = 2 * p + 1;
      const __m256i xa =
          _mm256_loadu_si256((const __m256i *)(rows[ta / 3] + col + (size_t)(ta % 3) * nch));
      const __m256i xb =
          tb < 9
              ? _mm256_loadu_si256((const __m256i *)(rows[tb / 3] + col + (size_t)(tb % 3) * nch))
              : _mm256_setzero_si256();
      acc_lo = _mm256_add_epi32(acc_lo, _mm256_madd_epi16(_mm256_unpacklo_epi16(xa, xb), wl[p]));
      acc_hi = _mm256_add_epi32(acc_hi, _mm256_madd_epi16(_mm256_unpackhi_epi16(xa, xb), wh[p]));
    }
    const __m256i v = _mm256_packs_epi32(x86_mbqm(acc_lo, &g.lo), x86_mbqm(acc_hi, &g.hi));
    const __m128i l = clamp16(c, _mm256_castsi256_si128(v));
    const __m128i h = clamp16(c, _mm256_extracti128_si256(v, 1));
    _mm_storeu_si128((__m128i *)(out_row + (size_t)ox * nch + ch), _mm_packs_epi16(l, h));
  }
}

/* One output row of the trailing 8-channel group from the same row buffer. */
static void dw8_row(const dw_ctx_t *c, const int16_t *const *rows, int32_t nch, int32_t stride,
                    int32_t out_w, const int16_t *w, int32_t ch, int8_t *out_row) {
  const __m256i bias = bias8(c->bias, ch);
  const x86_rq_t rq = x86_rq_make(_mm256_loadu_si256((const __m256i *)(c->q->multiplier + ch)),
                                  _mm256_loadu_si256((const __m256i *)(c->q->shift + ch)));
  __m128i wl[DW_PAIRS], wh[DW_PAIRS];
  for (int p = 0; p < DW_PAIRS; ++p) {
    wl[p] = _mm_loadu_si128((const __m128i *)(w + (size_t)p * 16));
    wh[p] = _mm_loadu_si128((const __m128i *)(w + (size_t)p * 16 + 8));
  }
  for (int32_t ox = 0; ox < out_w; ++ox) {
    const size_t col = (size_t)ox * stride * nch + ch;
    __m128i acc_lo = _mm_setzero_si128(), acc_hi = _mm_setzero_si128();
#pragma GCC unroll 5
    for (int p = 0; p < DW_PAIRS; ++p) {
      const int ta = 2 * p, tb = 2 * p + 1;
      const __m128i xa =
          _mm_loadu_si128((const __m128i *)(rows[ta / 3] + col + (size_t)(ta % 3) * nch));
      const __m128i xb =
          tb < 9 ? _mm_loadu_si128((const __m128i *)(rows[tb / 3] + col + (size_t)(tb % 3) * nch))
                 : _mm_setzero_si128();
      acc_lo = _mm_add_epi32(acc_lo, _mm_madd_epi16(_mm_unpacklo_epi16(xa, xb), wl[p]));
      acc_hi = _mm_add_epi32(acc_hi, _mm_madd_epi16(_mm_unpackhi_epi16(xa, xb), wh[p]));
    }
    const __m256i v = x86_mbqm(_mm256_add_epi32(_mm256_set_m128i(acc_hi, acc_lo), bias), &rq);
    const __m128i l =
        clamp16(c, _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1)));
    _mm_storel_epi64((__m128i *)(out_row + (size_t)ox * nch + ch), _mm_packs_epi16(l, l));
  }
}

#if NN_DW_AVX512
/* Two 16-channel groups at once in 512-bit registers: per 128-bit lane the taps interleave as in
 * the 256-bit path, so each register is the two groups' 256-bit vectors side by side. */
static inline __m512i join(__m256i lo, __m256i hi) {
  return _mm512_inserti64x4(_mm512_castsi256_si512(lo), hi, 1);
}

static void dw32_row(const dw_ctx_t *c, const int16_t *const *rows, int32_t nch, int32_t stride,
                     int32_t out_w, const int16_t *w, int32_t ch, int8_t *out_row) {
  /* Lane order of the lo / hi accumulators: channels [0-3, 8-11, 16-19, 24-27] and
   * [4-7, 12-15, 20-23, 28-31] of the 32. */
  static const int32_t k_lo[16] = {0, 1, 2, 3, 8, 9, 10, 11, 16, 17, 18, 19, 24, 25, 26, 27};
  static const int32_t k_hi[16] = {4, 5, 6, 7, 12, 13, 14, 15, 20, 21, 22, 23, 28, 29, 30, 31};
  const __m512i ilo = _mm512_loadu_si512(k_lo), ihi = _mm512_loadu_si512(k_hi);
  const __m512i m0 = _mm512_loadu_si512(c->q->multiplier + ch);
  const __m512i m1 = _mm512_loadu_si512(c->q->multiplier + ch + 16);
  const __m512i s0 = _mm512_loadu_si512(c->q->shift + ch);
  const __m512i s1 = _mm512_loadu_si512(c->q->shift + ch + 16);
  z_rq_t rl =
      z_rq_make(_mm512_permutex2var_epi32(m0, ilo, m1), _mm512_permutex2var_epi32(s0, ilo, s1));
  z_rq_t rh =
      z_rq_make(_mm512_permutex2var_epi32(m0, ihi, m1), _mm512_permutex2var_epi32(s0, ihi, s1));
  const int left = rl.any_left | rh.any_left;
  const int folded = rl.max_right <= 22 && rh.max_right <= 22;
  if (folded) {
    z_rq_fold_zp(&rl, c->p->output_zp);
    z_rq_fold_zp(&rh, c->p->output_zp);
  }
  __m512i bl = _mm512_setzero_si512(), bh = bl;
  if (c->bias != NULL) {
    const __m512i b0 = _mm512_loadu_si512(c->bias + ch), b1 = _mm512_loadu_si512(c->bias + ch + 16);
    bl = _mm512_permutex2var_epi32(b0, ilo, b1);
    bh = _mm512_permutex2var_epi32(b0, ihi, b1);
  }
  __m512i wl[DW_PAIRS], wh[DW_PAIRS];
  for (int p = 0; p < DW_PAIRS; ++p) {
    const int16_t *a = w + (size_t)p * 32, *b = w + (size_t)DW_PAIRS * 32 + (size_t)p * 32;
    wl[p] = join(_mm256_loadu_si256((const __m256i *)a), _mm256_loadu_si256((const __m256i *)b));
    wh[p] = join(_mm256_loadu_si256((const __m256i *)(a + 16)),
                 _mm256_loadu_si256((const __m256i *)(b + 16)));
  }
  const __m512i zp = _mm512_set1_epi32(c->p->output_zp);
  const int clamp = c->p->act.min > -128 || c->p->act.max < 127;
  /* Saturation commutes with min and max, so the clamp bounds saturate too. */
  const __m256i lo8 = _mm256_set1_epi8((int8_t)qmath_clamp_i32(c->p->act.min, -128, 127));
  const __m256i hi8 = _mm256_set1_epi8((int8_t)qmath_clamp_i32(c->p->act.max, -128, 127));
  for (int32_t ox = 0; ox < out_w; ++ox) {
    const size_t col = (size_t)ox * stride * nch + ch;
    __m512i acc_lo = bl, acc_hi = bh;
#pragma GCC unroll 5
    for (int p = 0; p < DW_PAIRS; ++p) {
      const int ta = 2 * p, tb = 2 * p + 1;
      const __m512i xa = _mm512_loadu_si512(rows[ta / 3] + col + (size_t)(ta % 3) * nch);
      const __m512i xb = tb < 9 ? _mm512_loadu_si512(rows[tb / 3] + col + (size_t)(tb % 3) * nch)
                                : _mm512_setzero_si512();
      /* VPDPWSSD: the pair products and the accumulation in one instruction (without VNNI,
       * vpmaddwd + vpaddd: the same wrapping sum). */
      acc_lo = DW_DPWSSD(acc_lo, _mm512_unpacklo_epi16(xa, xb), wl[p]);
      acc_hi = DW_DPWSSD(acc_hi, _mm512_unpackhi_epi16(xa, xb), wh[p]);
    }
    __m512i vl = z_mbqm(acc_lo, &rl, left);
    __m512i vh = z_mbqm(acc_hi, &rh, left);
    if (!folded) {
      vl = _mm512_add_epi32(vl, zp);
      vh = _mm512_add_epi32(vh, zp);
    }
    /* Per 128-bit lane L the in-lane pack gives channels 8L..8L+7 in order; saturating to int16
     * and then to int8 is the int8 saturation, and the clamp runs on the 32 narrowed bytes. */
    __m256i b8 = _mm512_cvtsepi16_epi8(_mm512_packs_epi32(vl, vh));
    if (clamp) {
      b8 = _mm256_min_epi8(_mm256_max_epi8(b8, lo8), hi8);
    }
    _mm256_storeu_si256((__m256i *)(out_row + (size_t)ox * nch + ch), b8);
  }
}
#if NN_DW_NO_VNNI
#define DW_RANGE_FN nn_x86y_depthwise_s8_range
#else
#define DW_RANGE_FN nn_x86z_depthwise_s8_range
#endif
#else
#define DW_RANGE_FN nn_x86_depthwise_s8_range
#endif

scout_status_t DW_RANGE_FN(const nn_conv_params_t *params, const nn_per_channel_quant_t *quant,
                           const nn_dims_t *input_dims, const int8_t *input,
                           const nn_dims_t *filter_dims, const int8_t *filter, const int32_t *bias,
                           const nn_dims_t *output_dims, int8_t *output, const nn_range_t *range,
                           const nn_scratch_t *scratch) {
  if (!dw_supported(params, input_dims, filter_dims, output_dims)) {
    return nn_depthwise_conv2d_s8_range(params, quant, input_dims, input, filter_dims, filter, bias,
                                        output_dims, output, range, scratch);
  }
  if (!nn_conv_args_valid(quant, input, filter, output, range, output_dims)) {
    return SCOUT_ERR_ARG;
  }
  dw_header_t h;
  memcpy(&h, filter, sizeof h);
  if (h.magic != DW_MAGIC || h.c != output_dims->c) {
    return SCOUT_ERR_ARG;
  }
  const int16_t *w16 = (const int16_t *)(filter + sizeof h);
  const int16_t *w8 = (const int16_t *)(filter + sizeof h + dw_w16_bytes(h.g16));
  const int8_t *raw = filter + sizeof h + dw_w16_bytes(h.g16) + dw_w8_bytes(h.has8);
  dw_ctx_t c;
  c.bias = bias;
  c.q = quant;
  c.p = params;
  c.zp_in16 = _mm256_set1_epi16((int16_t)params->input_zp);
  c.zp_in8 = _mm_set1_epi16((int16_t)params->input_zp);
  c.zp_out = _mm_set1_epi16((int16_t)params->output_zp);
  c.lo = _mm_set1_epi16((int16_t)params->act.min);
  c.hi = _mm_set1_epi16((int16_t)params->act.max);
  int8_t zrow[DW_CMAX];
  memset(zrow, (int8_t)params->input_zp, (size_t)h.c);
  const int32_t in_h = input_dims->h, in_w = input_dims->w, nch = h.c;
  const int32_t cb = range->ch_begin, ce = range->ch_end;
  /* Whole 16-channel groups inside the range go through the row buffer when it fits. */
  const int32_t cols = (output_dims->w - 1) * params->stride_w + 3;
  const int use_rows = (size_t)cols * nch * 3 <= DW_ROWBUF_ELEMS;
  const int32_t gb = (cb + 15) / 16;
  int32_t ge = ce / 16 < h.g16 ? ce / 16 : h.g16;
  if (!use_rows || ge < gb) {
    ge = gb;
  }
  /* The trailing 8-channel group too, when it lies in the range. */
  const int row8 = use_rows && h.has8 && h.g16 * 16 >= cb && h.g16 * 16 + 8 <= ce;
  const int32_t covered = (ge - gb) * 16 + (row8 ? 8 : 0);
  int16_t rowbuf[DW_ROWBUF_ELEMS] __attribute__((aligned(64)));
  int32_t cached[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  for (int32_t b = 0; b < output_dims->n; ++b) {
    const int8_t *in_b = input + (size_t)b * in_h * in_w * nch;
    cached[0] = cached[1] = cached[2] = INT32_MIN;
    for (int32_t oy = range->row_begin; oy < range->row_end; ++oy) {
      const int32_t y0 = oy * params->stride_h - params->pad_top;
      int8_t *out_row = output + ((size_t)b * output_dims->h + oy) * output_dims->w * nch;
      if (ge > gb || row8) {
        const int16_t *rows[3];
        for (int32_t ky = 0; ky < 3; ++ky) {
          const int32_t y = y0 + ky;
          const int32_t slot = (int32_t)(((uint32_t)(y + 3)) % 3u);
          int16_t *r = rowbuf + (size_t)slot * cols * nch;
          if (cached[slot] != y) {
            dw_widen_row(r, (y < 0 || y >= in_h) ? NULL : in_b + (size_t)y * in_w * nch, in_w, nch,
                         params->pad_left, cols, params->input_zp);
            cached[slot] = y;
          }
          rows[ky] = r;
        }
        int32_t g = gb;
#if NN_DW_AVX512
        for (; g + 2 <= ge; g += 2) {
          dw32_row(&c, rows, nch, params->stride_w, output_dims->w, w16 + (size_t)g * DW_PAIRS * 32,
                   g * 16, out_row);
        }
#endif
        for (; g < ge; ++g) {
          dw16_row(&c, rows, nch, params->stride_w, output_dims->w, w16 + (size_t)g * DW_PAIRS * 32,
                   g * 16, out_row);
        }
        if (row8) {
          dw8_row(&c, rows, nch, params->stride_w, output_dims->w, w8, h.g16 * 16, out_row);
        }
      }
      if (covered == ce - cb) {
        continue; /* every channel of the range done */
      }
      for (int32_t ox = 0; ox < output_dims->w; ++ox) {
        const int32_t x0 = ox * params->stride_w - params->pad_left;
        const int8_t *tap[9];
        for (int32_t ky = 0; ky < 3; ++ky) {
          const int32_t y = y0 + ky;
          for (int32_t kx = 0; kx < 3; ++kx) {
            const int32_t x = x0 + kx;
            tap[ky * 3 + kx] = (y < 0 || y >= in_h || x < 0 || x >= in_w)
                                   ? zrow
                                   : in_b + ((size_t)y * in_w + x) * nch;
          }
        }
        int8_t *dst = out_row + (size_t)ox * nch;
        int32_t ch = cb;
        while (ch < ce) {
          if (ch == gb * 16 && ge > gb) {
            ch = ge * 16;
            continue;
          }
          if (row8 && ch == h.g16 * 16) {
            ch += 8;
            continue;
          }
          if ((ch & 15) == 0 && ch + 16 <= ce && ch / 16 < h.g16) {
            dw16(&c, tap, w16 + (size_t)(ch / 16) * DW_PAIRS * 32, ch, dst);
            ch += 16;
          } else if (h.has8 && ch == h.g16 * 16 && ch + 8 <= ce) {
            dw8(&c, tap, w8, ch, dst);
            ch += 8;
          } else {
            dw1(&c, tap, raw, nch, ch, dst);
            ++ch;
          }
        }
      }
    }
  }
  return SCOUT_OK;
}
