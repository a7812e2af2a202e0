#include "nn/nn_conv1x1.h"

#include "nn/nn_conv2d.h"
#include "nn_internal.h"
#include "scout/qmath.h"

size_t nn_conv1x1_s8_scratch_size(const nn_dims_t *input, const nn_dims_t *filter,
                                  const nn_dims_t *output) {
  (void)input;
  (void)filter;
  (void)output;
  return 0;
}

scout_status_t nn_conv1x1_s8_prepare(const nn_conv_params_t *params, const nn_dims_t *input,
                                     const nn_dims_t *filter, const nn_dims_t *output) {
  const scout_status_t st = nn_conv2d_s8_prepare(params, input, filter, output);
  if (st != SCOUT_OK) {
    return st;
  }
  if (filter->h != 1 || filter->w != 1 || params->pad_top != 0 || params->pad_left != 0) {
    return SCOUT_ERR_UNSUPPORTED;
  }
  return SCOUT_OK;
}

scout_status_t nn_conv1x1_s8_range(const nn_conv_params_t *params,
                                   const nn_per_channel_quant_t *quant, const nn_dims_t *input_dims,
                                   const int8_t *input, const nn_dims_t *filter_dims,
                                   const int8_t *filter, const int32_t *bias,
                                   const nn_dims_t *output_dims, int8_t *output,
                                   const nn_range_t *range, const nn_scratch_t *scratch) {
  (void)scratch;
  if (nn_conv1x1_s8_prepare(params, input_dims, filter_dims, output_dims) != SCOUT_OK ||
      !nn_conv_args_valid(quant, input, filter, output, range, output_dims)) {
    return SCOUT_ERR_ARG;
  }
  const int32_t in_w = input_dims->w, in_c = input_dims->c;
  const int32_t out_w = output_dims->w, out_c = output_dims->c;
  const int32_t zp = params->input_zp;
  for (int32_t b = 0; b < output_dims->n; ++b) {
    for (int32_t oy = range->row_begin; oy < range->row_end; ++oy) {
      const int32_t y = oy * params->stride_h;
      for (int32_t ox = 0; ox < out_w; ++ox) {
        const int32_t x = ox * params->stride_w;
        const int8_t *px = input + (((size_t)b * input_dims->h + y) * in_w + x) * in_c;
        int8_t *po = output + (((size_t)b * output_dims->h + oy) * out_w + ox) * out_c;
        /* sum w (x - zp) = sum w x - zp sum w: the weight sum is folded into the bias term. */
        for (int32_t oc = range->ch_begin; oc < range->ch_end; ++oc) {
          const int8_t *w = filter + (size_t)oc * in_c;
          int32_t acc = 0;
          int32_t wsum = 0;
          for (int32_t ic = 0; ic < in_c; ++ic) {
            acc += (int32_t)w[ic] * (int32_t)px[ic];
            wsum += w[ic];
          }
          acc -= zp * wsum;
          if (bias != NULL) {
            acc = (int32_t)((uint32_t)acc + (uint32_t)bias[oc]); /* wraps as int32 hardware does */
          }
          int32_t v = qmath_multiply_by_quantized_multiplier(acc, quant->multiplier[oc],
                                                             (int)quant->shift[oc]);
          v += params->output_zp;
          po[oc] = (int8_t)qmath_clamp_i32(v, params->act.min, params->act.max);
        }
      }
    }
  }
  return SCOUT_OK;
}

scout_status_t nn_conv1x1_s8(const nn_conv_params_t *params, const nn_per_channel_quant_t *quant,
                             const nn_dims_t *input_dims, const int8_t *input,
                             const nn_dims_t *filter_dims, const int8_t *filter,
                             const int32_t *bias, const nn_dims_t *output_dims, int8_t *output,
                             const nn_scratch_t *scratch) {
  const nn_range_t all = nn_range_all(output_dims);
  return nn_conv1x1_s8_range(params, quant, input_dims, input, filter_dims, filter, bias,
                             output_dims, output, &all, scratch);
}
