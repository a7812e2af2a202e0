/* AVX2 kernels of the dispatch table (x86-64 host builds only; callers check the CPU first). */
#ifndef NN_X86_H
#define NN_X86_H

#include "nn/nn_dispatch.h"

/* CONV_2D and 1x1 share one packed format: int16 weights in groups of 8 output channels with
 * the input zero point folded into the bias. */
size_t nn_x86_conv_packed_size(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                               const nn_dims_t *filter_dims, const nn_dims_t *output_dims);
scout_status_t nn_x86_conv_pack(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                const nn_dims_t *filter_dims, const int8_t *filter,
                                const int32_t *bias, const nn_dims_t *output_dims, void *packed,
                                size_t packed_size);
scout_status_t nn_x86_conv1x1_s8_range(const nn_conv_params_t *params,
                                       const nn_per_channel_quant_t *quant,
                                       const nn_dims_t *input_dims, const int8_t *input,
                                       const nn_dims_t *filter_dims, const int8_t *filter,
                                       const int32_t *bias, const nn_dims_t *output_dims,
                                       int8_t *output, const nn_range_t *range,
                                       const nn_scratch_t *scratch);
scout_status_t nn_x86_conv2d_s8_range(const nn_conv_params_t *params,
                                      const nn_per_channel_quant_t *quant,
                                      const nn_dims_t *input_dims, const int8_t *input,
                                      const nn_dims_t *filter_dims, const int8_t *filter,
                                      const int32_t *bias, const nn_dims_t *output_dims,
                                      int8_t *output, const nn_range_t *range,
                                      const nn_scratch_t *scratch);

/* The same two kernels with AVX-512 VNNI (256-bit): int8 weights in groups of 8 output channels
 * by 4 taps, input offset by 128 and zero point folded into the bias. */
size_t nn_x86v_conv_packed_size(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                const nn_dims_t *filter_dims, const nn_dims_t *output_dims);
scout_status_t nn_x86v_conv_pack(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                 const nn_dims_t *filter_dims, const int8_t *filter,
                                 const int32_t *bias, const nn_dims_t *output_dims, void *packed,
                                 size_t packed_size);
scout_status_t nn_x86v_conv1x1_s8_range(const nn_conv_params_t *params,
                                        const nn_per_channel_quant_t *quant,
                                        const nn_dims_t *input_dims, const int8_t *input,
                                        const nn_dims_t *filter_dims, const int8_t *filter,
                                        const int32_t *bias, const nn_dims_t *output_dims,
                                        int8_t *output, const nn_range_t *range,
                                        const nn_scratch_t *scratch);
scout_status_t nn_x86v_conv2d_s8_range(const nn_conv_params_t *params,
                                       const nn_per_channel_quant_t *quant,
                                       const nn_dims_t *input_dims, const int8_t *input,
                                       const nn_dims_t *filter_dims, const int8_t *filter,
                                       const int32_t *bias, const nn_dims_t *output_dims,
                                       int8_t *output, const nn_range_t *range,
                                       const nn_scratch_t *scratch);

/* The same with 512-bit registers (AVX-512 F/BW/VL + VNNI): groups of 16 output channels. */
size_t nn_x86z_conv_packed_size(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                const nn_dims_t *filter_dims, const nn_dims_t *output_dims);
scout_status_t nn_x86z_conv_pack(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                 const nn_dims_t *filter_dims, const int8_t *filter,
                                 const int32_t *bias, const nn_dims_t *output_dims, void *packed,
                                 size_t packed_size);
scout_status_t nn_x86z_conv1x1_s8_range(const nn_conv_params_t *params,
                                        const nn_per_channel_quant_t *quant,
                                        const nn_dims_t *input_dims, const int8_t *input,
                                        const nn_dims_t *filter_dims, const int8_t *filter,
                                        const int32_t *bias, const nn_dims_t *output_dims,
                                        int8_t *output, const nn_range_t *range,
                                        const nn_scratch_t *scratch);
scout_status_t nn_x86z_conv2d_s8_range(const nn_conv_params_t *params,
                                       const nn_per_channel_quant_t *quant,
                                       const nn_dims_t *input_dims, const int8_t *input,
                                       const nn_dims_t *filter_dims, const int8_t *filter,
                                       const int32_t *bias, const nn_dims_t *output_dims,
                                       int8_t *output, const nn_range_t *range,
                                       const nn_scratch_t *scratch);

/* The same GEMM on int16 pairs for AVX-512 F/BW/VL without VNNI (its own packed layout). */
size_t nn_x86y_conv_packed_size(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                const nn_dims_t *filter_dims, const nn_dims_t *output_dims);
scout_status_t nn_x86y_conv_pack(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                 const nn_dims_t *filter_dims, const int8_t *filter,
                                 const int32_t *bias, const nn_dims_t *output_dims, void *packed,
                                 size_t packed_size);
scout_status_t nn_x86y_conv1x1_s8_range(const nn_conv_params_t *params,
                                        const nn_per_channel_quant_t *quant,
                                        const nn_dims_t *input_dims, const int8_t *input,
                                        const nn_dims_t *filter_dims, const int8_t *filter,
                                        const int32_t *bias, const nn_dims_t *output_dims,
                                        int8_t *output, const nn_range_t *range,
                                        const nn_scratch_t *scratch);
scout_status_t nn_x86y_conv2d_s8_range(const nn_conv_params_t *params,
                                       const nn_per_channel_quant_t *quant,
                                       const nn_dims_t *input_dims, const int8_t *input,
                                       const nn_dims_t *filter_dims, const int8_t *filter,
                                       const int32_t *bias, const nn_dims_t *output_dims,
                                       int8_t *output, const nn_range_t *range,
                                       const nn_scratch_t *scratch);

size_t nn_x86_depthwise_packed_size(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                    const nn_dims_t *filter_dims, const nn_dims_t *output_dims);
scout_status_t nn_x86_depthwise_pack(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                     const nn_dims_t *filter_dims, const int8_t *filter,
                                     const int32_t *bias, const nn_dims_t *output_dims,
                                     void *packed, size_t packed_size);
scout_status_t nn_x86_depthwise_s8_range(const nn_conv_params_t *params,
                                         const nn_per_channel_quant_t *quant,
                                         const nn_dims_t *input_dims, const int8_t *input,
                                         const nn_dims_t *filter_dims, const int8_t *filter,
                                         const int32_t *bias, const nn_dims_t *output_dims,
                                         int8_t *output, const nn_range_t *range,
                                         const nn_scratch_t *scratch);

/* The same kernel with 512-bit registers (AVX-512 F/BW), same packed weights. */
scout_status_t nn_x86z_depthwise_s8_range(const nn_conv_params_t *params,
                                          const nn_per_channel_quant_t *quant,
                                          const nn_dims_t *input_dims, const int8_t *input,
                                          const nn_dims_t *filter_dims, const int8_t *filter,
                                          const int32_t *bias, const nn_dims_t *output_dims,
                                          int8_t *output, const nn_range_t *range,
                                          const nn_scratch_t *scratch);

/* The 512-bit depthwise kernel without VNNI (AVX-512 F/BW/VL): vpmaddwd + vpaddd. */
scout_status_t nn_x86y_depthwise_s8_range(const nn_conv_params_t *params,
                                          const nn_per_channel_quant_t *quant,
                                          const nn_dims_t *input_dims, const int8_t *input,
                                          const nn_dims_t *filter_dims, const int8_t *filter,
                                          const int32_t *bias, const nn_dims_t *output_dims,
                                          int8_t *output, const nn_range_t *range,
                                          const nn_scratch_t *scratch);

scout_status_t nn_x86_add_s8(const nn_add_params_t *params, const int8_t *a, const int8_t *b,
                             int8_t *out, int32_t count);
/* The same with 512-bit registers. */
scout_status_t nn_x86z_add_s8(const nn_add_params_t *params, const int8_t *a, const int8_t *b,
                              int8_t *out, int32_t count);

/* The first convolution on a 1-channel frame with channel-summed int16 weights (nn_conv_gray.h):
 * 8 output channels per register, one vpmaddwd per pair of taps. */
scout_status_t nn_x86_conv_gray_s8_range(const nn_conv_params_t *params,
                                         const nn_per_channel_quant_t *quant,
                                         const nn_dims_t *input_dims, const int8_t *input,
                                         const nn_dims_t *filter_dims, const int16_t *filter,
                                         const int32_t *bias, const nn_dims_t *output_dims,
                                         int8_t *output, const nn_range_t *range);

/* The same with 16 channels per 512-bit register (AVX-512 F/BW/VL). */
scout_status_t nn_x86z_conv_gray_s8_range(const nn_conv_params_t *params,
                                          const nn_per_channel_quant_t *quant,
                                          const nn_dims_t *input_dims, const int8_t *input,
                                          const nn_dims_t *filter_dims, const int16_t *filter,
                                          const int32_t *bias, const nn_dims_t *output_dims,
                                          int8_t *output, const nn_range_t *range);

#endif
