/// @file nn_frame.h
/// Camera frame -> model input: the 8-bit grayscale pixels of the AI-deck camera mapped to
/// [-1, 1] (real = p / 127.5 - 1, the TF Object Detection API preprocessing), quantized with the
/// model input's scale and zero point (round half away from zero, saturated to int8) and
/// written once per pixel or replicated over the input channels. In integers only (no floating
/// point: it runs on the GAP8's fabric controller); for every input scale below 1 the bytes are
/// exactly those of the double-precision formula `round((p / 127.5 - 1) / scale) + zero_point`
/// (the argument is in nn_frame.c). `scout-nn run` converts .pgm / .png frames with it too.
#ifndef NN_FRAME_H
#define NN_FRAME_H

#include <stddef.h>
#include <stdint.h>

#include "nn/nn_model.h"
#include "scout/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Builds the 256-entry pixel -> int8 table of `input` (an int8 activation with a positive,
/// finite float32 scale: what nn_model_load accepts).
/// @param input  the model's input tensor
/// @param lut    [256] output, lut[p] = the int8 input value of pixel value p
/// @return SCOUT_OK, SCOUT_ERR_ARG (NULL, not int8, scale not a positive normal float32)
scout_status_t nn_frame_lut(const nn_model_tensor_t *input, int8_t lut[256]);

/// Converts `pixels` gray bytes through `lut` into `dst`, each written `channels` times
/// (1 for an engine with gray_input, else the input's C; 1..255).
/// @param gray     [pixels] 8-bit frame, row-major
/// @param dst      [pixels * channels] the model's int8 input (nn_engine_input)
/// @return SCOUT_OK or SCOUT_ERR_ARG (NULL, channels out of range)
scout_status_t nn_frame_to_input(const uint8_t *gray, size_t pixels, const int8_t lut[256],
                                 int32_t channels, int8_t *dst);

#ifdef __cplusplus
}
#endif
#endif
