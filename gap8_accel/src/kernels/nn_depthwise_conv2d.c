#include "nn/nn_depthwise_conv2d.h"

#include "nn_internal.h"
#include "scout/qmath.h"

size_t nn_depthwise_conv2d_s8_scratch_size(const nn_dims_t *input, const nn_dims_t *filter,
                                           const nn_dims_t *output) {
  (void)input;
  (void)filter;
  (void)output;
  return 0;
}

scout_status_t nn_depthwise_conv2d_s8_prepare(const nn_conv_params_t *params,
                                              const nn_dims_t *input, const nn_dims_t *filter,
                                              const nn_dims_t *output) {
  if (!nn_dims_valid(filter) || !nn_dims_valid(input) || !nn_dims_valid(output)) {
    return SCOUT_ERR_ARG;
  }
  if (filter->n != 1 || filter->c != output->c || output->c % input->c != 0) {
    return SCOUT_ERR_ARG;
  }
  if (!nn_conv_geometry_valid(params, input, filter->h, filter->w, output)) {
    return SCOUT_ERR_ARG;
  }
  return SCOUT_OK;
}

static inline int8_t requant(int32_t acc, const nn_per_channel_quant_t *q, int32_t oc,
                             const nn_conv_params_t *p) {
  int32_t v = qmath_multiply_by_quantized_multiplier(acc, q->multiplier[oc], (int)q->shift[oc]);
  v += p->output_zp;
  return (int8_t)qmath_clamp_i32(v, p->act.min, p->act.max);
}

/* 3x3, multiplier 1, no dilation: channels innermost so that the taps of one pixel are
 * contiguous in memory; the border columns fall back to the checked tap loop. */
static void dw3x3(const nn_conv_params_t *p, const nn_per_channel_quant_t *q, const nn_dims_t *id,
                  const int8_t *input, const int8_t *filter, const int32_t *bias,
                  const nn_dims_t *od, int8_t *output, const nn_range_t *r) {
  const int32_t in_h = id->h, in_w = id->w, c = id->c, out_w = od->w;
  const int32_t zp = p->input_zp;
  for (int32_t b = 0; b < od->n; ++b) {
    const int8_t *in_b = input + (size_t)b * in_h * in_w * c;
    for (int32_t oy = r->row_begin; oy < r->row_end; ++oy) {
      const int32_t y0 = oy * p->stride_h - p->pad_top;
      int8_t *out_row = output + (((size_t)b * od->h + oy) * out_w) * c;
      for (int32_t ox = 0; ox < out_w; ++ox) {
        const int32_t x0 = ox * p->stride_w - p->pad_left;
        for (int32_t ch = r->ch_begin; ch < r->ch_end; ++ch) {
          int32_t acc = 0;
          for (int32_t ky = 0; ky < 3; ++ky) {
            const int32_t y = y0 + ky;
            if (y < 0 || y >= in_h) {
              continue;
            }
            const int8_t *in_row = in_b + (size_t)y * in_w * c + ch;
            const int8_t *w_row = filter + (size_t)ky * 3 * c + ch;
            for (int32_t kx = 0; kx < 3; ++kx) {
              const int32_t x = x0 + kx;
              if (x >= 0 && x < in_w) {
                acc += (int32_t)w_row[(size_t)kx * c] * ((int32_t)in_row[(size_t)x * c] - zp);
              }
            }
          }
          if (bias != NULL) {
            acc = (int32_t)((uint32_t)acc + (uint32_t)bias[ch]);
          }
          out_row[(size_t)ox * c + ch] = requant(acc, q, ch, p);
        }
      }
    }
  }
}

static void dw_generic(const nn_conv_params_t *p, const nn_per_channel_quant_t *q,
                       const nn_dims_t *id, const int8_t *input, const nn_dims_t *fd,
                       const int8_t *filter, const int32_t *bias, const nn_dims_t *od,
                       int8_t *output, const nn_range_t *r) {
  const int32_t in_h = id->h, in_w = id->w, in_c = id->c, out_w = od->w, out_c = od->c;
  const int32_t mult = out_c / in_c;
  for (int32_t b = 0; b < od->n; ++b) {
    const int8_t *in_b = input + (size_t)b * in_h * in_w * in_c;
    for (int32_t oy = r->row_begin; oy < r->row_end; ++oy) {
      const int32_t y0 = oy * p->stride_h - p->pad_top;
      int8_t *out_row = output + (((size_t)b * od->h + oy) * out_w) * out_c;
      for (int32_t ox = 0; ox < out_w; ++ox) {
        const int32_t x0 = ox * p->stride_w - p->pad_left;
        for (int32_t oc = r->ch_begin; oc < r->ch_end; ++oc) {
          const int32_t ic = oc / mult;
          int32_t acc = 0;
          for (int32_t ky = 0; ky < fd->h; ++ky) {
            const int32_t y = y0 + ky * p->dilation_h;
            if (y < 0 || y >= in_h) {
              continue;
            }
            for (int32_t kx = 0; kx < fd->w; ++kx) {
              const int32_t x = x0 + kx * p->dilation_w;
              if (x < 0 || x >= in_w) {
                continue;
              }
              const int32_t xv = in_b[((size_t)y * in_w + x) * in_c + ic];
              const int32_t wv = filter[((size_t)ky * fd->w + kx) * out_c + oc];
              acc += wv * (xv - p->input_zp);
            }
          }
          if (bias != NULL) {
            acc = (int32_t)((uint32_t)acc + (uint32_t)bias[oc]); /* wraps as int32 hardware does */
          }
          out_row[(size_t)ox * out_c + oc] = requant(acc, q, oc, p);
        }
      }
    }
  }
}

scout_status_t nn_depthwise_conv2d_s8_range(const nn_conv_params_t *params,
                                            const nn_per_channel_quant_t *quant,
                                            const nn_dims_t *input_dims, const int8_t *input,
                                            const nn_dims_t *filter_dims, const int8_t *filter,
                                            const int32_t *bias, const nn_dims_t *output_dims,
                                            int8_t *output, const nn_range_t *range,
                                            const nn_scratch_t *scratch) {
  (void)scratch;
  if (nn_depthwise_conv2d_s8_prepare(params, input_dims, filter_dims, output_dims) != SCOUT_OK ||
      !nn_conv_args_valid(quant, input, filter, output, range, output_dims)) {
    return SCOUT_ERR_ARG;
  }
  if (filter_dims->h == 3 && filter_dims->w == 3 && input_dims->c == output_dims->c &&
      params->dilation_h == 1 && params->dilation_w == 1) {
    dw3x3(params, quant, input_dims, input, filter, bias, output_dims, output, range);
  } else {
    dw_generic(params, quant, input_dims, input, filter_dims, filter, bias, output_dims, output,
               range);
  }
  return SCOUT_OK;
}

scout_status_t nn_depthwise_conv2d_s8(const nn_conv_params_t *params,
                                      const nn_per_channel_quant_t *quant,
                                      const nn_dims_t *input_dims, const int8_t *input,
                                      const nn_dims_t *filter_dims, const int8_t *filter,
                                      const int32_t *bias, const nn_dims_t *output_dims,
                                      int8_t *output, const nn_scratch_t *scratch) {
  const nn_range_t all = nn_range_all(output_dims);
  return nn_depthwise_conv2d_s8_range(params, quant, input_dims, input, filter_dims, filter, bias,
                                      output_dims, output, &all, scratch);
}
