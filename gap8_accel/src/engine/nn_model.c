// Accessors of a loaded model (the loader and its checks are in nn_model_check.c).
#include "nn/nn_model.h"

#include <string.h>

static const char *const op_names[NN_OP_COUNT] = {
    "?",       "CONV_2D",       "DEPTHWISE_CONV_2D", "ADD",     "PAD",
    "RESHAPE", "CONCATENATION", "LOGISTIC",          "QUANTIZE"};

const char *nn_model_op_name(uint32_t op) {
  return op < NN_OP_COUNT ? op_names[op] : "?";
}

uint32_t nn_model_crc32(uint32_t crc, const void *data, size_t n) {
  // Nibble table: 64 bytes of constants, fast enough for a one-time check of a few MB.
  static const uint32_t tab[16] = {0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu,
                                   0x76DC4190u, 0x6B6B51F4u, 0x4DB26158u, 0x5005713Cu,
                                   0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
                                   0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};
  const uint8_t *p = (const uint8_t *)data;
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    crc = (crc >> 4) ^ tab[crc & 15u];
    crc = (crc >> 4) ^ tab[crc & 15u];
  }
  return ~crc;
}

uint32_t nn_model_tensor_elems(const nn_model_tensor_t *t) {
  uint32_t n = 1;
  for (uint32_t i = 0; i < 4; ++i) {
    n *= (uint32_t)t->dims[i];
  }
  return n;
}

uint32_t nn_model_tensor_bytes(const nn_model_tensor_t *t) {
  return nn_model_tensor_elems(t) * (t->dtype == NN_DTYPE_INT32 ? 4u : 1u);
}

uint16_t nn_model_layer_input(const nn_model_t *model, const nn_model_layer_t *layer, uint32_t i) {
  return model->index[layer->input_index + i];
}

const char *nn_model_label(const nn_model_t *model, int32_t class_id) {
  // Names for files without labels: constants, so the result outlives any buffer (no heap).
  static const char *const unnamed[NN_MAX_SSD_CLASSES] = {
      "class_1",  "class_2",  "class_3",  "class_4",  "class_5",  "class_6",
      "class_7",  "class_8",  "class_9",  "class_10", "class_11", "class_12",
      "class_13", "class_14", "class_15", "class_16"};
  if (model == NULL || model->ssd == NULL || class_id < 0 ||
      class_id >= (int32_t)model->ssd->num_classes) {
    return "?";
  }
  if (model->labels == NULL) {
    return unnamed[class_id];
  }
  // The loader checked the blob: exactly num_classes NUL-terminated names.
  const char *p = model->labels;
  for (int32_t k = 0; k < class_id; ++k) {
    p += strlen(p) + 1u;
  }
  return p;
}

const void *nn_model_const_data(const nn_model_t *model, uint16_t id) {
  if (id == NN_NO_TENSOR || model->tensors[id].kind != NN_TENSOR_CONSTANT) {
    return NULL;
  }
  return model->base + model->tensors[id].data_off;
}

const int32_t *nn_model_layer_requant(const nn_model_t *model, const nn_model_layer_t *layer) {
  if (layer->requant_count == 0) {
    return NULL;
  }
  return (const int32_t *)(const void *)(model->base + layer->requant_off);
}

uint64_t nn_model_layer_macs(const nn_model_t *model, const nn_model_layer_t *layer) {
  const nn_model_tensor_t *out = &model->tensors[layer->output];
  uint64_t taps = (uint64_t)layer->kernel_h * layer->kernel_w;
  if (layer->op == NN_OP_CONV_2D) {
    const nn_model_tensor_t *w = &model->tensors[layer->weights];
    return (uint64_t)nn_model_tensor_elems(out) * taps * (uint64_t)w->dims[3];
  }
  if (layer->op == NN_OP_DEPTHWISE_CONV_2D) {
    return (uint64_t)nn_model_tensor_elems(out) * taps;
  }
  return 0;
}

uint32_t nn_model_layer_params(const nn_model_t *model, const nn_model_layer_t *layer) {
  uint32_t n = 0;
  if (layer->weights != NN_NO_TENSOR) {
    n += nn_model_tensor_elems(&model->tensors[layer->weights]);
  }
  if (layer->bias != NN_NO_TENSOR) {
    n += nn_model_tensor_elems(&model->tensors[layer->bias]);
  }
  return n;
}
