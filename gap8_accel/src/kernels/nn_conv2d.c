#include "nn/nn_conv2d.h"

#include "nn_internal.h"
#include "scout/qmath.h"

size_t nn_conv2d_s8_scratch_size(const nn_dims_t *input, const nn_dims_t *filter,
                                 const nn_dims_t *output) {
  (void)input;
  (void)filter;
  (void)output;
  return 0;
}

scout_status_t nn_conv2d_s8_prepare(const nn_conv_params_t *params, const nn_dims_t *input,
                                    const nn_dims_t *filter, const nn_dims_t *output) {
  if (!nn_dims_valid(filter) || !nn_dims_valid(input) || !nn_dims_valid(output)) {
    return SCOUT_ERR_ARG;
  }
  if (input->c != filter->c || output->c != filter->n) {
    return SCOUT_ERR_ARG;
  }
  if (!nn_conv_geometry_valid(params, input, filter->h, filter->w, output)) {
    return SCOUT_ERR_ARG;
  }
  return SCOUT_OK;
}

scout_status_t nn_conv2d_s8_range(const nn_conv_params_t *params,
                                  const nn_per_channel_quant_t *quant, const nn_dims_t *input_dims,
                                  const int8_t *input, const nn_dims_t *filter_dims,
                                  const int8_t *filter, const int32_t *bias,
                                  const nn_dims_t *output_dims, int8_t *output,
                                  const nn_range_t *range, const nn_scratch_t *scratch) {
  (void)scratch;
  if (nn_conv2d_s8_prepare(params, input_dims, filter_dims, output_dims) != SCOUT_OK ||
      !nn_conv_args_valid(quant, input, filter, output, range, output_dims)) {
    return SCOUT_ERR_ARG;
  }
  const int32_t in_h = input_dims->h, in_w = input_dims->w, in_c = input_dims->c;
  const int32_t k_h = filter_dims->h, k_w = filter_dims->w;
  const int32_t out_w = output_dims->w, out_c = output_dims->c;
  const int32_t in_zp = params->input_zp;
  for (int32_t b = 0; b < output_dims->n; ++b) {
    const int8_t *in_b = input + (size_t)b * in_h * in_w * in_c;
    for (int32_t oy = range->row_begin; oy < range->row_end; ++oy) {
      const int32_t y0 = oy * params->stride_h - params->pad_top;
      int8_t *out_row = output + (((size_t)b * output_dims->h + oy) * out_w) * out_c;
      for (int32_t ox = 0; ox < out_w; ++ox) {
        const int32_t x0 = ox * params->stride_w - params->pad_left;
        for (int32_t oc = range->ch_begin; oc < range->ch_end; ++oc) {
          const int8_t *w_oc = filter + (size_t)oc * k_h * k_w * in_c;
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
              const int8_t *px = in_b + ((size_t)y * in_w + x) * in_c;
              const int8_t *wk = w_oc + ((size_t)ky * k_w + kx) * in_c;
              for (int32_t ic = 0; ic < in_c; ++ic) {
                acc += (int32_t)wk[ic] * ((int32_t)px[ic] - in_zp);
              }
            }
          }
          if (bias != NULL) {
            acc = (int32_t)((uint32_t)acc + (uint32_t)bias[oc]); /* wraps as int32 hardware does */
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

scout_status_t nn_conv2d_s8(const nn_conv_params_t *params, const nn_per_channel_quant_t *quant,
                            const nn_dims_t *input_dims, const int8_t *input,
                            const nn_dims_t *filter_dims, const int8_t *filter, const int32_t *bias,
                            const nn_dims_t *output_dims, int8_t *output,
                            const nn_scratch_t *scratch) {
  const nn_range_t all = nn_range_all(output_dims);
  return nn_conv2d_s8_range(params, quant, input_dims, input, filter_dims, filter, bias,
                            output_dims, output, &all, scratch);
}
