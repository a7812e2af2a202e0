/* AVX-512 VNNI (256-bit, EVEX) CONV_2D and 1x1 convolution as a GEMM, the same structure as
 * nn_x86_conv.c but with the reduction in groups of 4 int8 products per int32 lane
 * (_mm256_dpbusd_epi32, unsigned x signed, no saturation). The input is made unsigned by adding
 * 128 (x ^ 0x80), and both that offset and the input zero point are folded into the bias at
 * pack time: sum w (x - zp) = sum w (x + 128) - (zp + 128) sum w. Padded taps hold zp + 128 so
 * that they cancel exactly as the reference skips them. */
#include <immintrin.h>
#include <string.h>

#include "nn/nn_conv1x1.h"
#include "nn/nn_conv2d.h"
#include "nn_x86.h"
#include "nn_x86_common.h"
#include "nn_x86_requant.h"

#define CONV_MAGIC 0x56363858u /* "X86V" */
#define CONV_MR 6              /* output pixels per micro-tile */
#define CONV_KMAX 4096         /* largest reduction depth kept on the stack */

typedef struct conv_header {
  uint32_t magic;
  int32_t k;  /* kh * kw * in_c */
  int32_t kp; /* k rounded up to even */
  int32_t n;  /* output channels */
  int32_t groups;
  int32_t input_zp;
  int32_t kh, kw, in_c;
  int32_t reserved[7];
} conv_header_t;

static int32_t conv_groups(int32_t n) {
  return (n + 7) / 8;
}

size_t nn_x86v_conv_packed_size(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                const nn_dims_t *filter_dims, const nn_dims_t *output_dims) {
  if (params == NULL ||
      nn_conv2d_s8_prepare(params, input_dims, filter_dims, output_dims) != SCOUT_OK) {
    return 0;
  }
  const int64_t k = (int64_t)filter_dims->h * filter_dims->w * filter_dims->c;
  if (k > CONV_KMAX) {
    return 0;
  }
  const int64_t kp = (k + 3) & ~(int64_t)3;
  const int64_t g = conv_groups(filter_dims->n);
  return sizeof(conv_header_t) + (size_t)(g * 8 * 4) + (size_t)(g * kp * 8);
}

static int32_t *conv_bias(void *packed) {
  return (int32_t *)((uint8_t *)packed + sizeof(conv_header_t));
}

static int8_t *conv_weights(void *packed, int32_t groups) {
  return (int8_t *)((uint8_t *)packed + sizeof(conv_header_t) + (size_t)groups * 8 * 4);
}

scout_status_t nn_x86v_conv_pack(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                 const nn_dims_t *filter_dims, const int8_t *filter,
                                 const int32_t *bias, const nn_dims_t *output_dims, void *packed,
                                 size_t packed_size) {
  const size_t need = nn_x86v_conv_packed_size(params, input_dims, filter_dims, output_dims);
  if (need == 0 || packed == NULL || filter == NULL || packed_size != need) {
    return SCOUT_ERR_ARG;
  }
  conv_header_t h;
  memset(&h, 0, sizeof h);
  h.magic = CONV_MAGIC;
  h.k = filter_dims->h * filter_dims->w * filter_dims->c;
  h.kp = (h.k + 3) & ~3;
  h.n = filter_dims->n;
  h.groups = conv_groups(h.n);
  h.input_zp = params->input_zp;
  h.kh = filter_dims->h;
  h.kw = filter_dims->w;
  h.in_c = filter_dims->c;
  memcpy(packed, &h, sizeof h);
  int32_t *pb = conv_bias(packed);
  int8_t *pw = conv_weights(packed, h.groups);
  for (int32_t oc = 0; oc < h.groups * 8; ++oc) {
    int64_t wsum = 0;
    const int32_t g = oc / 8, lane = oc % 8;
    for (int32_t kk = 0; kk < h.kp; ++kk) {
      const int32_t w = (oc < h.n && kk < h.k) ? filter[(size_t)oc * h.k + kk] : 0;
      wsum += w;
      /* [group][k quad][lane][4]: one 256-bit load gives 8 channels x 4 taps. */
      pw[(((size_t)g * (h.kp / 4) + kk / 4) * 8 + lane) * 4 + (kk & 3)] = (int8_t)w;
    }
    const int64_t b = (oc < h.n && bias != NULL) ? bias[oc] : 0;
    /* The reference accumulates in int32; wrapping here keeps the same bits. */
    pb[oc] = (int32_t)(uint32_t)(uint64_t)(b - ((int64_t)params->input_zp + 128) * wsum);
  }
  return SCOUT_OK;
}

static inline __m256i conv_bcast(const uint8_t *p) {
  int32_t v;
  memcpy(&v, p, sizeof v);
  return _mm256_set1_epi32(v);
}

/* acc += the four uint8 x int8 products per int32 lane (no saturation). */
static inline __attribute__((always_inline)) __m256i conv_mac(__m256i acc, __m256i x, __m256i w) {
  return _mm256_dpbusd_epi32(acc, x, w);
}

/* x + 128 as unsigned bytes. */
static void offset_row(uint8_t *dst, const int8_t *src, int32_t count) {
  const __m256i bias = _mm256_set1_epi8((char)0x80);
  int32_t i = 0;
  for (; i + 32 <= count; i += 32) {
    _mm256_storeu_si256((__m256i *)(dst + i),
                        _mm256_xor_si256(_mm256_loadu_si256((const __m256i *)(src + i)), bias));
  }
  if (i + 16 <= count) {
    _mm_storeu_si128(
        (__m128i *)(dst + i),
        _mm_xor_si128(_mm_loadu_si128((const __m128i *)(src + i)), _mm256_castsi256_si128(bias)));
    i += 16;
  }
  if (i + 8 <= count) {
    _mm_storel_epi64(
        (__m128i *)(dst + i),
        _mm_xor_si128(_mm_loadl_epi64((const __m128i *)(src + i)), _mm256_castsi256_si128(bias)));
    i += 8;
  }
  for (; i < count; ++i) {
    dst[i] = (uint8_t)(src[i] ^ 0x80);
  }
}

/* One A row: the taps of output pixel (b, oy, ox) in (ky, kx, c) order, padding = zp. */
static void im2col_row(uint8_t *dst, const nn_conv_params_t *p, const nn_dims_t *id,
                       const int8_t *in_b, const conv_header_t *h, int32_t oy, int32_t ox) {
  const int32_t c = h->in_c;
  const int32_t y0 = oy * p->stride_h - p->pad_top, x0 = ox * p->stride_w - p->pad_left;
  uint8_t *d = dst;
  for (int32_t ky = 0; ky < h->kh; ++ky) {
    const int32_t y = y0 + ky * p->dilation_h;
    if (y >= 0 && y < id->h && p->dilation_w == 1 && x0 >= 0 && x0 + h->kw <= id->w) {
      /* The whole filter row lies in the image: one contiguous run of kw * c bytes. */
      offset_row(d, in_b + ((size_t)y * id->w + x0) * c, h->kw * c);
      d += (size_t)h->kw * c;
      continue;
    }
    for (int32_t kx = 0; kx < h->kw; ++kx, d += c) {
      const int32_t x = x0 + kx * p->dilation_w;
      if (y < 0 || y >= id->h || x < 0 || x >= id->w) {
        memset(d, (uint8_t)(p->input_zp + 128), (size_t)c);
      } else {
        offset_row(d, in_b + ((size_t)y * id->w + x) * c, c);
      }
    }
  }
  for (int32_t i = h->k; i < h->kp; ++i) {
    dst[i] = 0;
  }
}

/* One 1x1 A row: the pixel's channels offset to unsigned, padded to a multiple of 4. */
#define FILL_ROW(row, px, k, kp)              \
  do {                                        \
    offset_row(row, px, k);                   \
    for (int32_t i_ = (k); i_ < (kp); ++i_) { \
      (row)[i_] = 0;                          \
    }                                         \
  } while (0)

typedef uint8_t conv_a_t; /* A row elements */
typedef int8_t conv_w_t;  /* packed weights */
#define CONV_KSTEP 4      /* reduction steps per int32 lane */
#include "nn_x86_conv_tile.h"

scout_status_t nn_x86v_conv1x1_s8_range(const nn_conv_params_t *params,
                                        const nn_per_channel_quant_t *quant,
                                        const nn_dims_t *input_dims, const int8_t *input,
                                        const nn_dims_t *filter_dims, const int8_t *filter,
                                        const int32_t *bias, const nn_dims_t *output_dims,
                                        int8_t *output, const nn_range_t *range,
                                        const nn_scratch_t *scratch) {
  return x86_conv_entry(1, nn_x86v_conv_packed_size, conv_run, params, quant, input_dims, input,
                        filter_dims, filter, bias, output_dims, output, range, scratch);
}

scout_status_t nn_x86v_conv2d_s8_range(const nn_conv_params_t *params,
                                       const nn_per_channel_quant_t *quant,
                                       const nn_dims_t *input_dims, const int8_t *input,
                                       const nn_dims_t *filter_dims, const int8_t *filter,
                                       const int32_t *bias, const nn_dims_t *output_dims,
                                       int8_t *output, const nn_range_t *range,
                                       const nn_scratch_t *scratch) {
  return x86_conv_entry(0, nn_x86v_conv_packed_size, conv_run, params, quant, input_dims, input,
                        filter_dims, filter, bias, output_dims, output, range, scratch);
}
