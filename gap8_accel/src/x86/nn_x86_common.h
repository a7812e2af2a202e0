/* Scalar helpers shared by the x86 kernel tables (no intrinsics: safe under any flags). */
#ifndef NN_X86_COMMON_H
#define NN_X86_COMMON_H

#include <string.h>

#include "../kernels/nn_internal.h" /* nn_conv_args_valid: the argument check of every conv entry */
#include "nn/nn_conv1x1.h"
#include "nn/nn_conv2d.h"
#include "nn/nn_dispatch.h"

/* A table's re-layout size of a CONV_2D layer (0: the table leaves the layer to the reference
 * kernel). */
typedef size_t (*x86_conv_size_fn_t)(const nn_conv_params_t *, const nn_dims_t *, const nn_dims_t *,
                                     const nn_dims_t *);
/* A table's GEMM driver over its packed weights; pointwise: 1x1 stride-s rows read in place. */
typedef scout_status_t (*x86_conv_run_fn_t)(const nn_conv_params_t *,
                                            const nn_per_channel_quant_t *, const nn_dims_t *,
                                            const int8_t *, const nn_dims_t *, const int8_t *,
                                            const nn_dims_t *, int8_t *, const nn_range_t *, int);

/* The conv1x1 (only_1x1) and conv2d entries of the AVX2, VNNI and AVX-512 tables: the reference
 * kernel where the table does not re-lay out the layer, else the checks and the table's driver.
 * Inlined with constant size and run, so each entry calls its own functions directly. */
static inline __attribute__((always_inline)) scout_status_t x86_conv_entry(
    int only_1x1, x86_conv_size_fn_t size, x86_conv_run_fn_t run, const nn_conv_params_t *params,
    const nn_per_channel_quant_t *quant, const nn_dims_t *input_dims, const int8_t *input,
    const nn_dims_t *filter_dims, const int8_t *filter, const int32_t *bias,
    const nn_dims_t *output_dims, int8_t *output, const nn_range_t *range,
    const nn_scratch_t *scratch) {
  if (size(params, input_dims, filter_dims, output_dims) == 0) {
    return only_1x1 ? nn_conv1x1_s8_range(params, quant, input_dims, input, filter_dims, filter,
                                          bias, output_dims, output, range, scratch)
                    : nn_conv2d_s8_range(params, quant, input_dims, input, filter_dims, filter,
                                         bias, output_dims, output, range, scratch);
  }
  if ((only_1x1 &&
       nn_conv1x1_s8_prepare(params, input_dims, filter_dims, output_dims) != SCOUT_OK) ||
      !nn_conv_args_valid(quant, input, filter, output, range, output_dims)) {
    return SCOUT_ERR_ARG;
  }
  const int pointwise = only_1x1 || (filter_dims->h == 1 && filter_dims->w == 1 &&
                                     params->pad_top == 0 && params->pad_left == 0);
  return run(params, quant, input_dims, input, filter_dims, filter, output_dims, output, range,
             pointwise);
}

/* One input row of the 1-channel first convolution as int16 x - zp: row y of the frame in_b
 * (in_h rows of in_w samples) at offset pl, zeros in the padding and for rows outside the frame;
 * len samples in all. Inlined into each table, so it is vectorised under that file's flags. */
static inline __attribute__((always_inline)) void x86_gray_fill_row(int16_t *r, const int8_t *in_b,
                                                                    int32_t y, int32_t in_h,
                                                                    int32_t in_w, int32_t len,
                                                                    int32_t pl, int32_t input_zp) {
  if (y < 0 || y >= in_h) {
    memset(r, 0, (size_t)len * sizeof(int16_t));
    return;
  }
  // Padding zeros around a branch-free interior (vectorised by the compiler).
  const int8_t *src = in_b + (size_t)y * in_w;
  const int32_t n_in = in_w < len - pl ? in_w : len - pl;
  memset(r, 0, (size_t)len * sizeof(int16_t));
  int16_t *d = r + pl;
  const int16_t zp = (int16_t)input_zp;
  for (int32_t x = 0; x < n_in; ++x) {
    d[x] = (int16_t)(src[x] - zp);
  }
}

#endif
