#include "nn/nn_frame.h"

// Pixel p maps to real (2p - 255) / 255, so q = round((2p - 255) / (255 s)) + zp with the
// float32 scale s = m 2^-sh (m the 24-bit mantissa). That quotient is computed exactly here:
// num = |2p - 255| 2^sh over den = 255 m, rounded half away from zero.
//
// Why this equals the double formula of scout-nn for s < 1 (sh >= 24): the exact quotient is
// never a tie (2 num is a multiple of 2^25, (2k + 1) den has at most 2^23 as a factor), so it
// is at least 1 / (2 den) = 1 / (510 m) away from one, while the three rounded double
// operations (p / 127.5, - 1, / s) err by less than 2^-51 / s = 2^(sh - 51) / m, smaller than
// that gap for sh < 42; from sh = 40 on, |quotient| >= 2^40 / (255 2^24) > 256 and both
// saturate. For s >= 1 (a nonsensical scale for an image) exact ties exist and a double that
// is not exact there might round the other way.
static int8_t quantize_pixel(int32_t n, uint32_t mant, int32_t sh, int32_t zp) {
  uint32_t mag = (uint32_t)(n < 0 ? -n : n);
  int64_t r;
  if (sh <= 0) {
    r = 0;  // |quotient| <= 255 / (255 2^23) < 1/2
  } else if (sh >= 40) {
    r = 1024;  // saturates whatever the zero point
  } else {
    uint64_t num = (uint64_t)mag << (uint32_t)sh;
    uint64_t den = 255u * (uint64_t)mant;
    uint64_t q = (2u * num + den) / (2u * den);
    r = q > 1024u ? 1024 : (int64_t)q;
  }
  int64_t v = (n < 0 ? -r : r) + zp;
  return (int8_t)(v < -128 ? -128 : v > 127 ? 127 : v);
}

scout_status_t nn_frame_lut(const nn_model_tensor_t *input, int8_t lut[256]) {
  if (input == NULL || lut == NULL || input->dtype != NN_DTYPE_INT8) {
    return SCOUT_ERR_ARG;
  }
  uint32_t bits = input->scale_bits;
  int32_t exp = (int32_t)((bits >> 23) & 0xFFu);
  if ((bits >> 31) != 0 || exp == 0 || exp == 0xFF) {
    return SCOUT_ERR_ARG;
  }
  uint32_t mant = (bits & 0x7FFFFFu) | 0x800000u;
  int32_t sh = 150 - exp;  // s = mant 2^(exp - 150)
  for (int32_t p = 0; p < 256; ++p) {
    lut[p] = quantize_pixel(2 * p - 255, mant, sh, input->zero_point);
  }
  return SCOUT_OK;
}

scout_status_t nn_frame_to_input(const uint8_t *gray, size_t pixels, const int8_t lut[256],
                                 int32_t channels, int8_t *dst) {
  if (gray == NULL || lut == NULL || dst == NULL || channels < 1 || channels > 255) {
    return SCOUT_ERR_ARG;
  }
  if (channels == 1) {
    for (size_t i = 0; i < pixels; ++i) {
      dst[i] = lut[gray[i]];
    }
    return SCOUT_OK;
  }
  size_t c = (size_t)channels;
  for (size_t i = 0; i < pixels; ++i) {
    int8_t v = lut[gray[i]];
    for (size_t k = 0; k < c; ++k) {
      dst[i * c + k] = v;
    }
  }
  return SCOUT_OK;
}
