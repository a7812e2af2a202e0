/* Checks and helpers shared by the kernel sources (not part of the public API). */
#ifndef NN_INTERNAL_H
#define NN_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "nn/nn_types.h"

static inline bool nn_dims_valid(const nn_dims_t *d) {
  return d != NULL && d->n >= 1 && d->h >= 1 && d->w >= 1 && d->c >= 1 &&
         nn_dims_count(d) < INT32_MAX;
}

static inline bool nn_i8_valid(int32_t v) {
  return v >= -128 && v <= 127;
}

static inline bool nn_act_valid(const nn_activation_t *a) {
  return nn_i8_valid(a->min) && nn_i8_valid(a->max) && a->min <= a->max;
}

static inline bool nn_quant_valid(int32_t multiplier, int32_t shift) {
  return multiplier >= 0 && shift >= -31 && shift <= 30;
}

static inline bool nn_range_valid(const nn_range_t *r, const nn_dims_t *out) {
  return r != NULL && r->row_begin >= 0 && r->row_begin <= r->row_end && r->row_end <= out->h &&
         r->ch_begin >= 0 && r->ch_begin <= r->ch_end && r->ch_end <= out->c;
}

/* Every per-channel factor of channels [begin, end) is a valid requantization (checked once
 * per call, before the loops). */
static inline bool nn_per_channel_valid(const nn_per_channel_quant_t *q, int32_t begin,
                                        int32_t end) {
  if (q == NULL || q->multiplier == NULL || q->shift == NULL) {
    return false;
  }
  for (int32_t c = begin; c < end; ++c) {
    if (!nn_quant_valid(q->multiplier[c], q->shift[c])) {
      return false;
    }
  }
  return true;
}

/* The argument check of every convolution entry (reference kernels and x86 tables), after its
 * shape check (prepare) passed: data pointers present, the range inside out (rows of out->h,
 * channels of out->c) and a valid requantization for each channel of the range. filter is
 * int8 or, for the gray first convolution, int16. */
bool nn_conv_args_valid(const nn_per_channel_quant_t *quant, const int8_t *input,
                        const void *filter, const int8_t *output, const nn_range_t *range,
                        const nn_dims_t *out);

/* Shared by CONV_2D, DEPTHWISE_CONV_2D and 1x1: the parameters and the spatial geometry. */
bool nn_conv_geometry_valid(const nn_conv_params_t *p, const nn_dims_t *in, int32_t kh, int32_t kw,
                            const nn_dims_t *out);

#endif
