/* AVX2 version of nn_conv_gray_s8_range (x86-64 host builds only; callers check the CPU). Output
 * channels are the vector lanes: per output pixel the in-image taps (x - input_zp, 0 outside)
 * are paired, and one vpmaddwd per tap pair adds w0 x0 + w1 x1 for 8 channels (exact: |w| <= 381,
 * |x - zp| <= 255). The folded weights are re-laid out per call (a few hundred int16) into
 * channel groups of tap pairs. */
#include <immintrin.h>
#include <string.h>

#include "nn/nn_conv_gray.h"
#include "nn_x86.h"
#include "nn_x86_common.h"
#include "nn_x86_requant.h"

enum { GRAY_MAX_TAPS = 50, GRAY_MAX_GROUPS = 16 };

enum { GRAY_ROWS_MAX = 7, GRAY_ROW_LEN = 1024 };

static inline void gray_store(int8_t *o, __m256i acc, const x86_rq_t *rq, __m256i zp_out,
                              __m256i lo, __m256i hi, int32_t n) {
  __m256i r = _mm256_add_epi32(x86_mbqm(acc, rq), zp_out);
  r = _mm256_min_epi32(_mm256_max_epi32(r, lo), hi);
  const __m128i p16 = _mm_packs_epi32(_mm256_castsi256_si128(r), _mm256_extracti128_si256(r, 1));
  const __m128i p8 = _mm_packs_epi16(p16, p16);
  if (n == 8) {
    _mm_storel_epi64((__m128i *)(void *)o, p8);
  } else {
    int8_t tmp[16];
    _mm_storeu_si128((__m128i *)(void *)tmp, p8);
    memcpy(o, tmp, (size_t)n);
  }
}

/* Undilated rows: each input row the output row needs is widened once to int16 (x - zp, 0 in the
 * padding), so that the taps (kx, kx + 1) of a pixel are one 32-bit load; the weights are paired
 * within each kernel row (the odd last tap with 0). */
static scout_status_t gray_rows(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                const int8_t *input, int32_t k_h, int32_t k_w,
                                const nn_dims_t *output_dims, int8_t *output,
                                const nn_range_t *range, const int16_t *filter, int32_t groups,
                                const x86_rq_t *rq, const __m256i *b0, __m256i zp_out, __m256i lo,
                                __m256i hi) {
  const int32_t taps = k_h * k_w, pr = (k_w + 1) / 2, pairs = k_h * pr;
  const int32_t c0 = range->ch_begin, nch = range->ch_end - range->ch_begin;
  __m256i w[GRAY_MAX_GROUPS][GRAY_ROWS_MAX * ((GRAY_ROWS_MAX + 1) / 2)];
  for (int32_t g = 0; g < groups; ++g) {
    for (int32_t ky = 0; ky < k_h; ++ky) {
      for (int32_t q = 0; q < pr; ++q) {
        int16_t lane[16];
        for (int32_t k = 0; k < 8; ++k) {
          const int32_t oc = c0 + 8 * g + k;
          const int ok = oc < range->ch_end;
          const int32_t t = ky * k_w + 2 * q;
          lane[2 * k] = ok ? filter[(size_t)oc * taps + t] : 0;
          lane[2 * k + 1] = ok && 2 * q + 1 < k_w ? filter[(size_t)oc * taps + t + 1] : 0;
        }
        w[g][ky * pr + q] = _mm256_loadu_si256((const __m256i *)(const void *)lane);
      }
    }
  }
  const int32_t in_h = input_dims->h, in_w = input_dims->w;
  const int32_t out_w = output_dims->w, out_c = output_dims->c, sw = params->stride_w;
  const int32_t len = (out_w - 1) * sw + k_w + 1, pl = params->pad_left;
  int16_t rows[GRAY_ROWS_MAX][GRAY_ROW_LEN];
  for (int32_t b = 0; b < output_dims->n; ++b) {
    const int8_t *in_b = input + (size_t)b * in_h * in_w;
    for (int32_t oy = range->row_begin; oy < range->row_end; ++oy) {
      const int32_t y0 = oy * params->stride_h - params->pad_top;
      for (int32_t ky = 0; ky < k_h; ++ky) {
        x86_gray_fill_row(rows[ky], in_b, y0 + ky * params->dilation_h, in_h, in_w, len, pl,
                          params->input_zp);
      }
      int8_t *out_row = output + (((size_t)b * output_dims->h + oy) * out_w) * out_c + c0;
      for (int32_t ox = 0; ox < out_w; ++ox) {
        __m256i xv[GRAY_ROWS_MAX * ((GRAY_ROWS_MAX + 1) / 2)];
        for (int32_t ky = 0; ky < k_h; ++ky) {
          const int16_t *r = rows[ky] + (size_t)ox * sw;
          for (int32_t q = 0; q < pr; ++q) {
            int32_t v;
            memcpy(&v, r + 2 * q, sizeof v);
            xv[ky * pr + q] = _mm256_set1_epi32(v);
          }
        }
        int8_t *o = out_row + (size_t)ox * out_c;
        for (int32_t g = 0; g < groups; ++g) {
          __m256i acc = b0[g];
          for (int32_t p = 0; p < pairs; ++p) {
            acc = _mm256_add_epi32(acc, _mm256_madd_epi16(w[g][p], xv[p]));
          }
          gray_store(o + 8 * g, acc, &rq[g], zp_out, lo, hi, nch - 8 * g < 8 ? nch - 8 * g : 8);
        }
      }
    }
  }
  return SCOUT_OK;
}

scout_status_t nn_x86_conv_gray_s8_range(const nn_conv_params_t *params,
                                         const nn_per_channel_quant_t *quant,
                                         const nn_dims_t *input_dims, const int8_t *input,
                                         const nn_dims_t *filter_dims, const int16_t *filter,
                                         const int32_t *bias, const nn_dims_t *output_dims,
                                         int8_t *output, const nn_range_t *range) {
  if (input_dims == NULL || filter_dims == NULL || range == NULL ||
      filter_dims->h * filter_dims->w > GRAY_MAX_TAPS ||
      range->ch_end - range->ch_begin > 8 * GRAY_MAX_GROUPS) {
    return nn_conv_gray_s8_range(params, quant, input_dims, input, filter_dims, filter, bias,
                                 output_dims, output, range);
  }
  if (nn_conv_gray_s8_prepare(params, input_dims, filter_dims, output_dims) != SCOUT_OK ||
      !nn_conv_args_valid(quant, input, filter, output, range, output_dims)) {
    return SCOUT_ERR_ARG;
  }
  const int32_t k_h = filter_dims->h, k_w = filter_dims->w, taps = k_h * k_w;
  const int32_t pairs = (taps + 1) / 2;
  const int32_t c0 = range->ch_begin, nch = range->ch_end - range->ch_begin;
  const int32_t groups = (nch + 7) / 8;
  if (nch == 0 || range->row_begin == range->row_end) {
    return SCOUT_OK;
  }
  __m256i w[GRAY_MAX_GROUPS][(GRAY_MAX_TAPS + 1) / 2];
  x86_rq_t rq[GRAY_MAX_GROUPS];
  __m256i b0[GRAY_MAX_GROUPS];
  for (int32_t g = 0; g < groups; ++g) {
    int32_t m[8], s[8], bb[8];
    for (int32_t p = 0; p < pairs; ++p) {
      int16_t lane[16];
      for (int32_t k = 0; k < 8; ++k) {
        const int32_t oc = c0 + 8 * g + k;
        const int ok = oc < range->ch_end;
        lane[2 * k] = ok ? filter[(size_t)oc * taps + 2 * p] : 0;
        lane[2 * k + 1] = ok && 2 * p + 1 < taps ? filter[(size_t)oc * taps + 2 * p + 1] : 0;
      }
      w[g][p] = _mm256_loadu_si256((const __m256i *)(const void *)lane);
    }
    for (int32_t k = 0; k < 8; ++k) {
      const int32_t oc = c0 + 8 * g + k;
      const int ok = oc < range->ch_end;
      m[k] = ok ? quant->multiplier[oc] : 0;
      s[k] = ok ? quant->shift[oc] : 0;
      bb[k] = ok && bias != NULL ? bias[oc] : 0;
    }
    rq[g] = x86_rq_make(_mm256_loadu_si256((const __m256i *)(const void *)m),
                        _mm256_loadu_si256((const __m256i *)(const void *)s));
    b0[g] = _mm256_loadu_si256((const __m256i *)(const void *)bb);
  }
  const __m256i zp_out = _mm256_set1_epi32(params->output_zp);
  const __m256i lo = _mm256_set1_epi32(params->act.min), hi = _mm256_set1_epi32(params->act.max);
  if (params->dilation_w == 1 && k_h <= GRAY_ROWS_MAX && k_w <= GRAY_ROWS_MAX &&
      (output_dims->w - 1) * params->stride_w + k_w + 1 <= GRAY_ROW_LEN) {
    return gray_rows(params, input_dims, input, k_h, k_w, output_dims, output, range, filter,
                     groups, rq, b0, zp_out, lo, hi);
  }
  const int32_t in_h = input_dims->h, in_w = input_dims->w;
  const int32_t out_w = output_dims->w, out_c = output_dims->c;
  const int32_t in_zp = params->input_zp;
  for (int32_t b = 0; b < output_dims->n; ++b) {
    const int8_t *in_b = input + (size_t)b * in_h * in_w;
    for (int32_t oy = range->row_begin; oy < range->row_end; ++oy) {
      const int32_t y0 = oy * params->stride_h - params->pad_top;
      int8_t *out_row = output + (((size_t)b * output_dims->h + oy) * out_w) * out_c;
      for (int32_t ox = 0; ox < out_w; ++ox) {
        const int32_t x0 = ox * params->stride_w - params->pad_left;
        uint16_t v[GRAY_MAX_TAPS + 1];
        for (int32_t ky = 0; ky < k_h; ++ky) {
          const int32_t y = y0 + ky * params->dilation_h;
          for (int32_t kx = 0; kx < k_w; ++kx) {
            const int32_t x = x0 + kx * params->dilation_w;
            const int in = y >= 0 && y < in_h && x >= 0 && x < in_w;
            v[ky * k_w + kx] = in ? (uint16_t)((int32_t)in_b[(size_t)y * in_w + x] - in_zp) : 0;
          }
        }
        v[taps] = 0;
        __m256i xv[(GRAY_MAX_TAPS + 1) / 2];
        for (int32_t p = 0; p < pairs; ++p) {
          xv[p] = _mm256_set1_epi32((int32_t)((uint32_t)v[2 * p] | ((uint32_t)v[2 * p + 1] << 16)));
        }
        int8_t *o = out_row + (size_t)ox * out_c + c0;
        for (int32_t g = 0; g < groups; ++g) {
          __m256i acc = b0[g];
          for (int32_t p = 0; p < pairs; ++p) {
            acc = _mm256_add_epi32(acc, _mm256_madd_epi16(w[g][p], xv[p]));
          }
          gray_store(o + 8 * g, acc, &rq[g], zp_out, lo, hi, nch - 8 * g < 8 ? nch - 8 * g : 8);
        }
      }
    }
  }
  return SCOUT_OK;
}
