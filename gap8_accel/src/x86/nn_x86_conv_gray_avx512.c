/* AVX-512 version of nn_conv_gray_s8_range: as the AVX2 one (nn_x86_conv_gray.c) with 16 output
 * channels per register and the merged 64-bit requantization (nn_x86_requant512.h). Undilated
 * layers with kernels up to 7x7 and rows up to 1024 samples; others go to the AVX2 version. */
#include <immintrin.h>
#include <string.h>

#include "nn/nn_conv_gray.h"
#include "nn_x86.h"
#include "nn_x86_common.h"
#include "nn_x86_requant512.h"

enum { ZG_GROUPS = 8, ZG_K = 7, ZG_ROW_LEN = 1024 };

scout_status_t nn_x86z_conv_gray_s8_range(const nn_conv_params_t *params,
                                          const nn_per_channel_quant_t *quant,
                                          const nn_dims_t *input_dims, const int8_t *input,
                                          const nn_dims_t *filter_dims, const int16_t *filter,
                                          const int32_t *bias, const nn_dims_t *output_dims,
                                          int8_t *output, const nn_range_t *range) {
  if (params == NULL || input_dims == NULL || filter_dims == NULL || output_dims == NULL ||
      range == NULL || params->dilation_w != 1 || filter_dims->h > ZG_K || filter_dims->w > ZG_K ||
      range->ch_end - range->ch_begin > 16 * ZG_GROUPS || output_dims->w < 1 ||
      (output_dims->w - 1) * params->stride_w + filter_dims->w + 1 > ZG_ROW_LEN) {
    return nn_x86_conv_gray_s8_range(params, quant, input_dims, input, filter_dims, filter, bias,
                                     output_dims, output, range);
  }
  if (nn_conv_gray_s8_prepare(params, input_dims, filter_dims, output_dims) != SCOUT_OK ||
      !nn_conv_args_valid(quant, input, filter, output, range, output_dims)) {
    return SCOUT_ERR_ARG;
  }
  const int32_t k_h = filter_dims->h, k_w = filter_dims->w, taps = k_h * k_w;
  const int32_t pr = (k_w + 1) / 2, pairs = k_h * pr;
  const int32_t c0 = range->ch_begin, nch = range->ch_end - range->ch_begin;
  const int32_t groups = (nch + 15) / 16;
  if (nch == 0 || range->row_begin == range->row_end) {
    return SCOUT_OK;
  }
  __m512i w[ZG_GROUPS][ZG_K * ((ZG_K + 1) / 2)];
  z_rq_t rq[ZG_GROUPS];
  __m512i b0[ZG_GROUPS];
  __mmask16 keep[ZG_GROUPS];
  int any_left = 0;
  for (int32_t g = 0; g < groups; ++g) {
    for (int32_t ky = 0; ky < k_h; ++ky) {
      for (int32_t q = 0; q < pr; ++q) {
        int16_t lane[32];
        for (int32_t k = 0; k < 16; ++k) {
          const int32_t oc = c0 + 16 * g + k;
          const int ok = oc < range->ch_end;
          const int32_t t = ky * k_w + 2 * q;
          lane[2 * k] = ok ? filter[(size_t)oc * taps + t] : 0;
          lane[2 * k + 1] = ok && 2 * q + 1 < k_w ? filter[(size_t)oc * taps + t + 1] : 0;
        }
        w[g][ky * pr + q] = _mm512_loadu_si512(lane);
      }
    }
    int32_t m[16], s[16], bb[16];
    for (int32_t k = 0; k < 16; ++k) {
      const int32_t oc = c0 + 16 * g + k;
      const int ok = oc < range->ch_end;
      m[k] = ok ? quant->multiplier[oc] : 0;
      s[k] = ok ? quant->shift[oc] : 0;
      bb[k] = ok && bias != NULL ? bias[oc] : 0;
    }
    rq[g] = z_rq_make(_mm512_loadu_si512(m), _mm512_loadu_si512(s));
    any_left |= rq[g].any_left;
    b0[g] = _mm512_loadu_si512(bb);
    const int32_t n = nch - 16 * g < 16 ? nch - 16 * g : 16;
    keep[g] = (__mmask16)((1u << n) - 1u);
  }
  const __m512i zp_out = _mm512_set1_epi32(params->output_zp);
  const __m512i lo = _mm512_set1_epi32(params->act.min), hi = _mm512_set1_epi32(params->act.max);
  const int32_t in_h = input_dims->h, in_w = input_dims->w;
  const int32_t out_w = output_dims->w, out_c = output_dims->c, sw = params->stride_w;
  const int32_t len = (out_w - 1) * sw + k_w + 1, pl = params->pad_left;
  int16_t rows[ZG_K][ZG_ROW_LEN];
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
        __m512i xv[ZG_K * ((ZG_K + 1) / 2)];
        for (int32_t ky = 0; ky < k_h; ++ky) {
          const int16_t *r = rows[ky] + (size_t)ox * sw;
          for (int32_t q = 0; q < pr; ++q) {
            int32_t v;
            memcpy(&v, r + 2 * q, sizeof v);
            xv[ky * pr + q] = _mm512_set1_epi32(v);
          }
        }
        int8_t *o = out_row + (size_t)ox * out_c;
        for (int32_t g = 0; g < groups; ++g) {
          __m512i acc = b0[g];
          for (int32_t p = 0; p < pairs; ++p) {
            acc = _mm512_add_epi32(acc, _mm512_madd_epi16(w[g][p], xv[p]));
          }
          __m512i v = any_left ? z_mbqm(acc, &rq[g], 1) : z_mbqm(acc, &rq[g], 0);
          v = _mm512_add_epi32(v, zp_out);
          v = _mm512_min_epi32(_mm512_max_epi32(v, lo), hi);
          _mm_mask_storeu_epi8(o + 16 * g, keep[g], _mm512_cvtepi32_epi8(v));
        }
      }
    }
  }
  return SCOUT_OK;
}
