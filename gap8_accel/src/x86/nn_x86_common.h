/* Scalar helpers shared by the x86 kernel tables (no intrinsics: safe under any flags). */
#ifndef NN_X86_COMMON_H
#define NN_X86_COMMON_H

#include <string.h>

#include "../kernels/nn_internal.h" /* nn_conv_args_valid: the argument check of every conv entry */
#include "nn/nn_dispatch.h"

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
