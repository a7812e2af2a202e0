#include "nn_internal.h"

bool nn_conv_args_valid(const nn_per_channel_quant_t *quant, const int8_t *input,
                        const void *filter, const int8_t *output, const nn_range_t *range,
                        const nn_dims_t *out) {
  return input != NULL && filter != NULL && output != NULL && nn_range_valid(range, out) &&
         nn_per_channel_valid(quant, range->ch_begin, range->ch_end);
}
