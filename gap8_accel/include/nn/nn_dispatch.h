/// @file nn_dispatch.h
/// Kernel dispatch table for the hot ops: 1x1 convolution, 3x3 depthwise convolution, the
/// general CONV_2D (the first 3x3 stride-2 layer), ADD and the first convolution on a grayscale
/// frame. Every entry has exactly the signature of the portable reference range kernel it
/// replaces and gives the same bytes. The portable table is always available; on x86-64 hosts
/// the fastest of the AVX2, AVX-512 VNNI (256-bit) and AVX-512 (512-bit) tables that the CPU
/// supports is chosen by run-time CPU detection, so a build runs on any x86-64 CPU.
///
/// Weight re-layout: an op may come with a pair of hooks, packed_size and pack. When the table
/// has them (non-NULL), the caller runs them once per layer at load time:
///   size = t->conv1x1_packed_size(params, input, filter, output);
///   if size > 0: t->conv1x1_pack(params, input, filter, weights, bias, output, buf, size)
///     and every later call of t->conv1x1 for that layer passes buf as `filter`;
///   if size == 0: the layer is not re-laid out and the calls pass the original weights.
/// The packed buffer may fold the bias and the input zero point, so the calls must pass the same
/// params, shapes and bias that were packed. Packed buffers need no particular alignment.
///
/// The SIMD kernels need no scratch (pass the reference kernels' scratch, or none) and keep their
/// work rows on the stack: up to about 140 KB per call, so threads that run them need stacks
/// of a few hundred KB (the host cluster's default 8 MB pthread stacks are plenty). They are
/// reentrant and may run on several threads at once on disjoint output ranges.
#ifndef NN_DISPATCH_H
#define NN_DISPATCH_H

#include <stddef.h>
#include <stdint.h>

#include "nn/nn_add.h"
#include "nn/nn_model.h"
#include "nn/nn_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/// A convolution range kernel, the signature of nn_conv2d_s8_range / nn_conv1x1_s8_range /
/// nn_depthwise_conv2d_s8_range.
typedef scout_status_t (*nn_conv_range_fn_t)(const nn_conv_params_t *params,
                                             const nn_per_channel_quant_t *quant,
                                             const nn_dims_t *input_dims, const int8_t *input,
                                             const nn_dims_t *filter_dims, const int8_t *filter,
                                             const int32_t *bias, const nn_dims_t *output_dims,
                                             int8_t *output, const nn_range_t *range,
                                             const nn_scratch_t *scratch);

/// Elementwise ADD, the signature of nn_add_s8 (split work by sub-ranges of the flat tensors).
typedef scout_status_t (*nn_add_fn_t)(const nn_add_params_t *params, const int8_t *a,
                                      const int8_t *b, int8_t *out, int32_t count);

/// The first CONV_2D on a 1-channel frame with channel-summed int16 weights, the signature of
/// nn_conv_gray_s8_range (nn_conv_gray.h; no packing, the folded weights are the input).
typedef scout_status_t (*nn_conv_gray_fn_t)(const nn_conv_params_t *params,
                                            const nn_per_channel_quant_t *quant,
                                            const nn_dims_t *input_dims, const int8_t *input,
                                            const nn_dims_t *filter_dims, const int16_t *filter,
                                            const int32_t *bias, const nn_dims_t *output_dims,
                                            int8_t *output, const nn_range_t *range);

/// Bytes of packed weights a layer needs; 0 = this layer keeps its original weights.
typedef size_t (*nn_pack_size_fn_t)(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                    const nn_dims_t *filter_dims, const nn_dims_t *output_dims);

/// Re-lays out one layer's weights (and may fold bias and input zero point) into `packed`.
/// @param bias    int32 [out channels] or NULL, the bias later calls pass
/// @param packed  packed_size bytes (the value the size hook returned)
/// @return SCOUT_OK, SCOUT_ERR_ARG (bad layer, NULL, wrong size)
typedef scout_status_t (*nn_pack_fn_t)(const nn_conv_params_t *params, const nn_dims_t *input_dims,
                                       const nn_dims_t *filter_dims, const int8_t *filter,
                                       const int32_t *bias, const nn_dims_t *output_dims,
                                       void *packed, size_t packed_size);

/// One set of kernels. Pack hooks are NULL for the portable table.
typedef struct nn_dispatch {
  const char *name;  ///< "ref", "avx2", "avx512vnni" or "avx512"
  nn_conv_range_fn_t conv1x1;
  nn_pack_size_fn_t conv1x1_packed_size;
  nn_pack_fn_t conv1x1_pack;
  nn_conv_range_fn_t depthwise;  ///< any DEPTHWISE_CONV_2D; 3x3 multiplier 1 is the fast case
  nn_pack_size_fn_t depthwise_packed_size;
  nn_pack_fn_t depthwise_pack;
  nn_conv_range_fn_t conv2d;  ///< any CONV_2D; small kernels with small depth are the fast case
  nn_pack_size_fn_t conv2d_packed_size;
  nn_pack_fn_t conv2d_pack;
  nn_add_fn_t add;
  nn_conv_gray_fn_t conv_gray;  ///< the grayscale first convolution (nn_conv_gray.h)
} nn_dispatch_t;

/// Selection values (the same numbers as nn_engine_kernels_t in nn_engine.h).
enum {
  NN_DISPATCH_REF = 0,   ///< portable reference kernels
  NN_DISPATCH_AUTO = 1,  ///< the fastest table this CPU runs (AVX2 on x86-64 if present)
};

/// The portable reference table (always available, no pack hooks).
const nn_dispatch_t *nn_dispatch_ref(void);

/// The AVX2 table, or NULL when the build has no x86 kernels or the CPU lacks AVX2.
const nn_dispatch_t *nn_dispatch_avx2(void);

/// The AVX-512 VNNI table (1x1 and CONV_2D with 256-bit VPDPBUSD, the rest as AVX2), or NULL
/// when the build has no x86 kernels or the CPU lacks AVX-512 VNNI / VL.
const nn_dispatch_t *nn_dispatch_vnni(void);

/// The AVX-512 table (1x1 and CONV_2D with 512-bit VPDPBUSD, 16 channels per register), or NULL
/// when the build has no x86 kernels or the CPU lacks AVX-512 F/BW/VL/VNNI.
const nn_dispatch_t *nn_dispatch_avx512(void);

/// The AVX-512 BW table for CPUs without VNNI (1x1 and CONV_2D with the 512-bit GEMM on int16
/// pairs, VPMADDWD; depthwise and ADD with 512-bit registers), or NULL when the build has no
/// x86 kernels or the CPU lacks AVX-512 F/BW/VL (it runs on VNNI CPUs too, more slowly).
const nn_dispatch_t *nn_dispatch_avx512bw(void);

/// NN_DISPATCH_REF: the reference table. NN_DISPATCH_AUTO: the first of the AVX-512, VNNI,
/// AVX-512 BW and AVX2 tables this CPU supports, else the reference table; on x86-64 hosts the
/// environment variable SCOUT_NN_ISA=avx2|avx512vnni|avx512|avx512bw picks that table instead (the
/// reference table if the CPU lacks it or the value is unknown), to measure older instruction sets.
/// Other values: NULL.
const nn_dispatch_t *nn_dispatch_select(int kernels);

/// True for a CONV_2D layer that runs on the 1x1 entry (1x1 filter, no padding).
int nn_dispatch_is_1x1(int32_t kernel_h, int32_t kernel_w, int32_t pad_top, int32_t pad_left);

/// Bytes of packed weights a whole model needs with table `t` (each layer 16-byte aligned);
/// 0 when nothing is re-laid out (e.g. the reference table).
size_t nn_dispatch_model_packed_size(const nn_dispatch_t *t, const nn_model_t *model);

/// Packs every convolution of `model` that `t` re-lays out, once, into `buf` (16-byte aligned,
/// at least nn_dispatch_model_packed_size bytes). layer_weights[li] (header->num_layers entries)
/// receives the packed weights of layer li, or NULL where the layer keeps its own weights.
/// @return SCOUT_OK, SCOUT_ERR_ARG (NULL, misaligned or small buffer, a layer the table refuses)
scout_status_t nn_dispatch_model_pack(const nn_dispatch_t *t, const nn_model_t *model, void *buf,
                                      size_t size, const int8_t **layer_weights);

#ifdef __cplusplus
}
#endif
#endif
