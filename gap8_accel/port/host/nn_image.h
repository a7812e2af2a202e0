/// @file nn_image.h
/// Host-side input/output files of scout-nn: .npy (int8 tensors), PGM (P5) and, when OpenCV's
/// imgcodecs is available, PNG frames, with the preprocessing the model's input needs.
#ifndef NN_IMAGE_H
#define NN_IMAGE_H

#include <stddef.h>
#include <stdint.h>

#include "nn/nn_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Fills `dst` (the model's int8 input, shape of `input`) from a file:
/// - .npy: an int8 array of exactly the input's shape (or without the leading 1), copied as is;
/// - .pgm / .png: an 8-bit grayscale frame of the input's H x W, mapped to [-1, 1]
///   (real = p / 127.5 - 1, the TF OD API preprocessing), quantized with the input's scale and
///   zero point, and replicated over the input's channels: nn_frame.h, the conversion of the
///   GAP8 application.
/// Returns 0, or -1 with a message in `msg`.
int nn_image_load_input(const char *path, const nn_model_tensor_t *input, int8_t *dst, char *msg,
                        size_t msg_size);

/// Writes an int8 array of `rank` dims as .npy. Returns 0 or -1 (message on stderr).
int nn_image_write_npy(const char *path, const int8_t *data, const int32_t *dims, uint32_t rank);

/// Decodes a PNG as 8-bit grayscale into a malloc'd buffer (*w x *h). Returns NULL with a
/// message when PNG support is not built or the file is not a PNG.
uint8_t *nn_image_read_png(const char *path, int32_t *w, int32_t *h, char *msg, size_t msg_size);

#ifdef __cplusplus
}
#endif
#endif
