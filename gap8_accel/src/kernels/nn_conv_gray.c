#include "nn/nn_conv_gray.h"

#include "nn/nn_conv2d.h"
#include "nn_internal.h"
#include "scout/qmath.h"

scout_status_t nn_conv_gray_fold(const nn_dims_t *filter_dims, const int8_t *filter,
                                 int16_t *folded) {
  if (filter == NULL || folded == NULL || !nn_dims_valid(filter_dims) || filter_dims->c > 258) {
    return SCOUT_ERR_ARG;
  }
  const int32_t taps = filter_dims->n * filter_dims->h * filter_dims->w, c = filter_dims->c;
  for (int32_t t = 0; t < taps; ++t) {
    int32_t sum = 0;
    for (int32_t i = 0; i < c; ++i) {
      sum += filter[(size_t)t * c + i];
    }
    folded[t] = (int16_t)sum;
  }
  return SCOUT_OK;
}

scout_status_t nn_conv_gray_s8_prepare(const nn_conv_params_t *params, const nn_dims_t *input,
                                       const nn_dims_t *filter, const nn_dims_t *output) {
  if (input == NULL || filter == NULL || input->c != 1 || filter->c != 1) {
    return SCOUT_ERR_ARG;
  }
  return nn_conv2d_s8_prepare(params, input, filter, output);
}

scout_status_t nn_conv_gray_s8_range(const nn_conv_params_t *params,
                                     const nn_per_channel_quant_t *quant,
                                     const nn_dims_t *input_dims, const int8_t *input,
                                     const nn_dims_t *filter_dims, const int16_t *filter,
                                     const int32_t *bias, const nn_dims_t *output_dims,
                                     int8_t *output, const nn_range_t *range) {
  if (nn_conv_gray_s8_prepare(params, input_dims, filter_dims, output_dims) != SCOUT_OK ||
      !nn_conv_args_valid(quant, input, filter, output, range, output_dims)) {
    return SCOUT_ERR_ARG;
  }
  const int32_t in_h = input_dims->h, in_w = input_dims->w;
  const int32_t k_h = filter_dims->h, k_w = filter_dims->w;
  const int32_t out_w = output_dims->w, out_c = output_dims->c;
  const int32_t in_zp = params->input_zp;
  for (int32_t b = 0; b < output_dims->n; ++b) {
    const int8_t *in_b = input + (size_t)b * in_h * in_w;
    for (int32_t oy = range->row_begin; oy < range->row_end; ++oy) {
      const int32_t y0 = oy * params->stride_h - params->pad_top;
      int8_t *out_row = output + (((size_t)b * output_dims->h + oy) * out_w) * out_c;
      for (int32_t ox = 0; ox < out_w; ++ox) {
        const int32_t x0 = ox * params->stride_w - params->pad_left;
        for (int32_t oc = range->ch_begin; oc < range->ch_end; ++oc) {
          const int16_t *w_oc = filter + (size_t)oc * k_h * k_w;
          int32_t acc = 0;
          for (int32_t ky = 0; ky < k_h; ++ky) {
            const int32_t y = y0 + ky * params->dilation_h;
            if (y < 0 || y >= in_h) {
              continue;
            }
            for (int32_t kx = 0; kx < k_w; ++kx) {
              const int32_t x = x0 + kx * params->dilation_w;
              if (x < 0 || x >= in_w) {
                continue;
              }
              acc += (int32_t)w_oc[ky * k_w + kx] * ((int32_t)in_b[(size_t)y * in_w + x] - in_zp);
            }
          }
          if (bias != NULL) {
            acc = (int32_t)((uint32_t)acc + (uint32_t)bias[oc]); /* as nn_conv2d_s8 */
          }
          int32_t v = qmath_multiply_by_quantized_multiplier(acc, quant->multiplier[oc],
                                                             (int)quant->shift[oc]);
          v += params->output_zp;
          out_row[(size_t)ox * out_c + oc] =
              (int8_t)qmath_clamp_i32(v, params->act.min, params->act.max);
        }
      }
    }
  }
  return SCOUT_OK;
}
