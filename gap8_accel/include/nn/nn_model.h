/// @file nn_model.h
/// The scout binary model format (".bin", docs/model_format.md) and its validating loader.
///
/// A model is one little-endian byte image: a 64-byte header, a tensor table, a layer table, an
/// index pool (layer input ids), the SSD post-processing config, and a data area holding the
/// weights, biases, per-channel requantization pairs, float scales, LOGISTIC tables and,
/// optionally, the anchors and the class names (label blob). Records have fixed sizes and natural
/// alignment, so the loader works in place (no copy, no heap): the model keeps pointers into the
/// caller's buffer, which must stay alive, unchanged and 4-byte aligned while the model is used.
///
/// The loader checks everything the engine later relies on (sizes, offsets, alignment, shapes,
/// op parameters, quantization parameters, tensor ids, the CRC32) and reads nothing outside the
/// buffer, so the engine does no validation in its loops.
#ifndef NN_MODEL_H
#define NN_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "nn/nn_types.h"
#include "scout/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// "SCNN" read as a little-endian uint32.
#define NN_MODEL_MAGIC 0x4E4E4353u
/// Format version written by tools/nn/import_tflite.py and accepted by this loader.
#define NN_MODEL_VERSION 1u
#define NN_MODEL_HEADER_BYTES 64u
#define NN_MODEL_TENSOR_BYTES 48u
#define NN_MODEL_LAYER_BYTES 64u
#define NN_MODEL_SSD_BYTES 128u
/// "No tensor" in a tensor-id field.
#define NN_NO_TENSOR 0xFFFFu
/// Limits of this build (a model beyond them is rejected as unsupported).
#define NN_MAX_TENSORS 1024u
#define NN_MAX_LAYERS 512u
#define NN_MAX_INPUTS 16u
#define NN_MAX_DIM 65535
#define NN_MAX_SSD_ASPECTS 8u
#define NN_MAX_SSD_LAYERS 8u
#define NN_MAX_SSD_CLASSES 16u
/// Longest class name in the label blob, in bytes without its NUL.
#define NN_MAX_LABEL_BYTES 31u

/// Layer operators (values are format constants, never renumber).
typedef enum nn_op {
  NN_OP_CONV_2D = 1,            ///< in, weights [Cout, Kh, Kw, Cin] int8, bias [Cout] int32
  NN_OP_DEPTHWISE_CONV_2D = 2,  ///< in, weights [1, Kh, Kw, C] int8, bias [C] int32
  NN_OP_ADD = 3,                ///< in1 + in2, same shape, 3 requant pairs (in1, in2, out)
  NN_OP_PAD = 4,                ///< zero-point padding of H and W
  NN_OP_RESHAPE = 5,            ///< same bytes, new shape
  NN_OP_CONCATENATION = 6,      ///< along param0 = axis, inputs share the output quantization
  NN_OP_LOGISTIC = 7,           ///< 256-entry int8 table at param0 (file offset)
  NN_OP_QUANTIZE = 8,           ///< int8 -> int8 requantization, 1 requant pair
  NN_OP_COUNT = 9
} nn_op_t;

/// Tensor data types.
typedef enum nn_dtype {
  NN_DTYPE_INT8 = 1,
  NN_DTYPE_INT32 = 2,
} nn_dtype_t;

/// Tensor kinds.
typedef enum nn_tensor_kind {
  NN_TENSOR_ACTIVATION = 0,  ///< produced at run time (memory from the plan)
  NN_TENSOR_CONSTANT = 1,    ///< weights or bias, bytes in the data area
} nn_tensor_kind_t;

/// File header, 64 bytes at offset 0.
typedef struct nn_model_header {
  uint32_t magic;         ///< NN_MODEL_MAGIC
  uint16_t version;       ///< NN_MODEL_VERSION
  uint16_t header_bytes;  ///< NN_MODEL_HEADER_BYTES
  uint32_t total_size;    ///< bytes of the whole image (= buffer size given to the loader)
  uint32_t crc32;         ///< CRC-32 (IEEE 802.3, reflected, init/xorout 0xFFFFFFFF) of [16, total)
  uint16_t num_tensors;   ///< 1 .. NN_MAX_TENSORS
  uint16_t num_layers;    ///< 1 .. NN_MAX_LAYERS, in execution order
  uint16_t input_tensor;  ///< id of the int8 input activation [1, H, W, C]
  uint16_t box_tensor;    ///< id of the int8 box encodings [1, N, 4]
  uint16_t score_tensor;  ///< id of the int8 class scores [1, N, C+1]
  uint16_t num_index;     ///< entries (uint16) of the index pool
  uint32_t tensor_off;    ///< tensor table: num_tensors * NN_MODEL_TENSOR_BYTES
  uint32_t layer_off;     ///< layer table: num_layers * NN_MODEL_LAYER_BYTES
  uint32_t index_off;     ///< index pool: num_index * 2 bytes
  uint32_t ssd_off;       ///< SSD config: NN_MODEL_SSD_BYTES
  uint32_t data_off;      ///< data area start (every blob lies in [data_off, data_off + data_size))
  uint32_t data_size;     ///< data area bytes
  uint32_t flags;         ///< reserved, 0
  uint32_t reserved[2];   ///< 0
} nn_model_header_t;

/// One tensor, 48 bytes.
typedef struct nn_model_tensor {
  uint8_t dtype;         ///< nn_dtype_t
  uint8_t kind;          ///< nn_tensor_kind_t
  uint8_t rank;          ///< 1 .. 4 (dims beyond rank are 1)
  uint8_t quant_axis;    ///< axis of per-channel scales, 0xFF = per tensor
  int32_t dims[4];       ///< shape, outermost first (NHWC for 4-D activations), each 1 .. 65535
  int32_t zero_point;    ///< int8: -128 .. 127 (0 for weights); int32 bias: 0
  uint32_t data_off;     ///< constants: file offset of the bytes (4-aligned); activations: 0
  uint32_t data_size;    ///< constants: bytes (= element count * dtype size); activations: 0
  uint32_t scale_off;    ///< file offset of scale_count float32 scales (4-aligned), 0 = none
  uint32_t scale_count;  ///< 0, 1 or dims[quant_axis]
  uint32_t scale_bits;   ///< float32 bits of the (first) scale, > 0 for activations
  uint32_t reserved;     ///< 0
} nn_model_tensor_t;

/// One layer, 64 bytes.
typedef struct nn_model_layer {
  uint8_t op;            ///< nn_op_t
  uint8_t padding;       ///< nn_padding_t (convolutions)
  uint16_t num_inputs;   ///< activation inputs (1, or 2 for ADD, 1..NN_MAX_INPUTS for CONCAT)
  uint16_t input_index;  ///< first entry of the inputs in the index pool
  uint16_t output;       ///< output activation id
  uint16_t weights;      ///< constant tensor id or NN_NO_TENSOR
  uint16_t bias;         ///< constant tensor id or NN_NO_TENSOR
  int8_t act_min;        ///< fused activation clamp, act_min <= act_max
  int8_t act_max;
  uint8_t kernel_h, kernel_w;      ///< 1 .. 15
  uint8_t stride_h, stride_w;      ///< 1 .. 4
  uint8_t dilation_h, dilation_w;  ///< 1 (other values are unsupported)
  uint8_t depth_multiplier;        ///< depthwise: 1
  uint8_t reserved0;
  int16_t pad_top, pad_left, pad_bottom, pad_right;  ///< explicit pads (conv: SAME resolved; PAD)
  uint16_t reserved1;
  uint32_t requant_off;    ///< file offset of requant_count int32 multipliers, then as many shifts
  uint32_t requant_count;  ///< conv: Cout (per channel); ADD: 3 (in1, in2, out); QUANTIZE: 1
  int32_t param0;          ///< ADD: left shift; CONCAT: axis; LOGISTIC: table offset
  int32_t param1;          ///< reserved, 0
  uint32_t reserved[4];    ///< 0
} nn_model_layer_t;

/// SSD post-processing config, 128 bytes, fixed point (Q16 = value * 65536), the fields of
/// nn_ssd_params_t / nn_ssd_anchor_config_t (nn_ssd.h).
typedef struct nn_model_ssd {
  uint16_t num_classes;       ///< object classes without background, 1 .. NN_MAX_SSD_CLASSES
  uint16_t max_detections;    ///< 1 .. 100
  uint16_t image_h, image_w;  ///< input frame size in pixels (= input tensor H, W)
  uint16_t num_layers;        ///< anchor generator feature maps, 1 .. NN_MAX_SSD_LAYERS
  uint16_t num_aspects;       ///< aspect ratios, 1 .. NN_MAX_SSD_ASPECTS
  uint8_t reduce_lowest;      ///< 1: lowest layer has 3 boxes (0.1@1, s@2, s@0.5)
  uint8_t scores_are_logits;  ///< 1: the score tensor is before the sigmoid
  uint8_t class_offset;       ///< score columns before class 0 (1: background first), 0 .. 1
  uint8_t reserved0;
  uint32_t num_anchors;  ///< anchors (= N of the output tensors)
  uint32_t anchors_off;  ///< file offset of num_anchors x {yc, xc, h, w} int32 Q16, 0 = generate
  int32_t scale_q16[4];  ///< box coder scales y, x, h, w (10, 10, 5, 5), > 0
  int32_t score_threshold_q16;  ///< [0, 65536]
  int32_t iou_threshold_q16;    ///< (0, 65536]
  int32_t min_scale_q16;        ///< anchor scale of layer 0 (0.2), > 0
  int32_t max_scale_q16;        ///< anchor scale of the last layer (0.95), >= min
  int32_t interpolated_q16;     ///< extra box at sqrt(s_i s_i+1) with this ratio, 0 = none (1.0)
  int32_t base_anchor_q16[2];   ///< base anchor height, width (1.0)
  int32_t aspects_q16[NN_MAX_SSD_ASPECTS];  ///< aspect ratios, > 0 (unused 0)
  uint8_t grid_h[NN_MAX_SSD_LAYERS];        ///< feature-map rows per layer, 1 .. 255 (unused 0)
  uint8_t grid_w[NN_MAX_SSD_LAYERS];        ///< feature-map columns per layer
  uint32_t labels_off;   ///< file offset of the label blob in the data area, 0 = no labels
  uint32_t labels_size;  ///< its bytes (0 = no labels): num_classes names, each 1 .. 31
                         ///< printable ASCII bytes (0x20 .. 0x7E) + NUL, nothing after the last
  uint32_t reserved;     ///< 0
} nn_model_ssd_t;

/// A loaded (validated) model: views into the caller's buffer.
typedef struct nn_model {
  const uint8_t *base;  ///< the image (4-byte aligned)
  uint32_t size;        ///< its size in bytes
  const nn_model_header_t *header;
  const nn_model_tensor_t *tensors;  ///< header->num_tensors records
  const nn_model_layer_t *layers;    ///< header->num_layers records
  const uint16_t *index;             ///< header->num_index input ids
  const nn_model_ssd_t *ssd;
  const char *labels;  ///< the label blob (ssd->num_classes NUL-terminated names), NULL = none
} nn_model_t;

/// Validates `size` bytes at `data` and fills `model`. On failure returns a negative status and
/// writes a NUL-terminated message of at most `msg_size` bytes into `msg` (may be NULL) that
/// names what is wrong ("layer 12 (CONV_2D): weights tensor 40 has 3 dims, expected 4").
/// SCOUT_ERR_FORMAT: malformed field; SCOUT_ERR_CHECKSUM: CRC mismatch; SCOUT_ERR_VERSION;
/// SCOUT_ERR_UNSUPPORTED: valid but beyond this build (op, dilation, limits); SCOUT_ERR_ARG:
/// NULL or misaligned buffer.
scout_status_t nn_model_load(nn_model_t *model, const void *data, size_t size, char *msg,
                             size_t msg_size);

/// CRC-32 (IEEE) of `n` bytes, as stored in the header (`crc` = 0 to start, chainable).
uint32_t nn_model_crc32(uint32_t crc, const void *data, size_t n);

/// Name of an op ("CONV_2D"); "?" for an unknown value.
const char *nn_model_op_name(uint32_t op);

/// Number of elements of a tensor (product of its dims).
uint32_t nn_model_tensor_elems(const nn_model_tensor_t *t);

/// Bytes of a tensor's elements (elements * dtype size).
uint32_t nn_model_tensor_bytes(const nn_model_tensor_t *t);

/// Inputs of a layer: the i-th input tensor id (i < num_inputs).
uint16_t nn_model_layer_input(const nn_model_t *model, const nn_model_layer_t *layer, uint32_t i);

/// Name of class `class_id` (0-based, background excluded, as nn_ssd_detection_t.class_id):
/// the model's label ("bottle"), "class_<class_id + 1>" when the file has no labels, "?" for a
/// class_id outside 0 .. num_classes - 1. Never NULL; points into the model or a constant.
const char *nn_model_label(const nn_model_t *model, int32_t class_id);

/// Pointer to the bytes of constant tensor `id`, or NULL for an activation / NN_NO_TENSOR.
const void *nn_model_const_data(const nn_model_t *model, uint16_t id);

/// Requantization pairs of a layer ({multiplier, shift} * requant_count), NULL when none.
const int32_t *nn_model_layer_requant(const nn_model_t *model, const nn_model_layer_t *layer);

/// Multiply-accumulates of one layer (conv: out elems * Kh * Kw * Cin; depthwise: out elems *
/// Kh * Kw; other ops 0).
uint64_t nn_model_layer_macs(const nn_model_t *model, const nn_model_layer_t *layer);

/// Parameters of one layer (weights + bias elements).
uint32_t nn_model_layer_params(const nn_model_t *model, const nn_model_layer_t *layer);

#ifdef __cplusplus
}
#endif
#endif
