// Validation of a model image (nn_model_load): the header, every tensor record, the layers in
// execution order (shared fields, then one check per op from op_checks[], as TFLite Micro's
// per-op Prepare) and the SSD post-processing config. Nothing is trusted before it is checked:
// every offset is bounded before it is read, so the fuzzer may feed anything.
#include <stddef.h>
#include <string.h>

#include "nn/nn_model.h"
#include "nn_msg.h"

_Static_assert(sizeof(nn_model_header_t) == NN_MODEL_HEADER_BYTES, "header layout");
_Static_assert(sizeof(nn_model_tensor_t) == NN_MODEL_TENSOR_BYTES, "tensor layout");
_Static_assert(sizeof(nn_model_layer_t) == NN_MODEL_LAYER_BYTES, "layer layout");
_Static_assert(sizeof(nn_model_ssd_t) == NN_MODEL_SSD_BYTES, "ssd layout");
_Static_assert(offsetof(nn_model_ssd_t, labels_off) == 116, "ssd layout: labels_off");
_Static_assert(offsetof(nn_model_ssd_t, labels_size) == 120, "ssd layout: labels_size");
_Static_assert(offsetof(nn_model_ssd_t, reserved) == 124, "ssd layout: reserved");

typedef struct check {
  const uint8_t *base;
  uint32_t size;
  const nn_model_header_t *h;
  const nn_model_tensor_t *t;
  const nn_model_layer_t *l;
  const uint16_t *index;
  uint8_t ready[NN_MAX_TENSORS / 8];  // tensors with a value so far (constants, input, outputs)
  nn_msg_t msg;
} check_t;

// ---------------------------------------------------------------------------------------------
// Messages. A check fails with a template in which each '%' stands for the next number, e.g.
// fail(c, st, "kernel %x% outside 1..15", NUMS(kh, kw)); NO_NUMS for plain text.

#define NUMS(...) \
  (const int64_t[]){__VA_ARGS__}, sizeof((const int64_t[]){__VA_ARGS__}) / sizeof(int64_t)
#define NO_NUMS NULL, 0u

static scout_status_t fail(check_t *c, scout_status_t st, const char *tmpl, const int64_t *nums,
                           size_t n) {
  size_t k = 0;
  for (const char *p = tmpl; *p != '\0'; ++p) {
    if (*p == '%' && k < n) {
      nn_msg_int(&c->msg, nums[k++]);
    } else {
      const char ch[2] = {*p, '\0'};
      nn_msg_str(&c->msg, ch);
    }
  }
  return st;
}

// "tensor <i>: " + template.
static scout_status_t fail_tensor(check_t *c, uint32_t i, scout_status_t st, const char *tmpl,
                                  const int64_t *nums, size_t n) {
  nn_msg_str(&c->msg, "tensor ");
  nn_msg_int(&c->msg, i);
  nn_msg_str(&c->msg, ": ");
  return fail(c, st, tmpl, nums, n);
}

// "layer <li> (<op name>): " + template.
static scout_status_t fail_layer(check_t *c, uint32_t li, scout_status_t st, const char *tmpl,
                                 const int64_t *nums, size_t n) {
  nn_msg_str(&c->msg, "layer ");
  nn_msg_int(&c->msg, li);
  nn_msg_str(&c->msg, " (");
  nn_msg_str(&c->msg, nn_model_op_name(c->l[li].op));
  nn_msg_str(&c->msg, "): ");
  return fail(c, st, tmpl, nums, n);
}

// ---------------------------------------------------------------------------------------------
// Helpers.

// A positive, finite, non-denormal-zero float32 given by its bits. For such values the integer
// order of the bits is the numeric order, which lets the loader compare floats without an FPU.
static int float_positive(uint32_t bits) {
  uint32_t exp = (bits >> 23) & 0xFFu;
  return (bits >> 31) == 0 && exp != 0xFFu && bits != 0;
}

static int in_file(const check_t *c, uint32_t off, uint64_t len, uint32_t align) {
  return off >= NN_MODEL_HEADER_BYTES && (off % align) == 0 && (uint64_t)off + len <= c->size;
}

static int in_data(const check_t *c, uint32_t off, uint64_t len, uint32_t align) {
  return (off % align) == 0 && off >= c->h->data_off &&
         (uint64_t)off + len <= (uint64_t)c->h->data_off + c->h->data_size;
}

static uint32_t rd32(const uint8_t *p) {
  uint32_t v;
  memcpy(&v, p, 4);
  return v;
}

static int is_ready(const check_t *c, uint32_t id) {
  return (c->ready[id >> 3] & (1u << (id & 7u))) != 0;
}

static void set_ready(check_t *c, uint32_t id) {
  c->ready[id >> 3] |= (uint8_t)(1u << (id & 7u));
}

static const nn_model_tensor_t *layer_input(const check_t *c, const nn_model_layer_t *l,
                                            uint32_t k) {
  return &c->t[c->index[l->input_index + k]];
}

static int same_quant(const nn_model_tensor_t *a, const nn_model_tensor_t *b) {
  return a->scale_bits == b->scale_bits && a->zero_point == b->zero_point;
}

static int same_shape(const nn_model_tensor_t *a, const nn_model_tensor_t *b) {
  return a->rank == b->rank && memcmp(a->dims, b->dims, sizeof(a->dims)) == 0;
}

// ---------------------------------------------------------------------------------------------
// Header.

static scout_status_t check_header_ident(check_t *c) {
  const nn_model_header_t *h = c->h;
  if (h->magic != NN_MODEL_MAGIC) {
    return fail(c, SCOUT_ERR_FORMAT, "bad magic (not a scout model)", NO_NUMS);
  }
  if (h->version != NN_MODEL_VERSION) {
    return fail(c, SCOUT_ERR_VERSION, "unsupported format version % (this build reads version 1)",
                NUMS(h->version));
  }
  if (h->header_bytes != NN_MODEL_HEADER_BYTES) {
    return fail(c, SCOUT_ERR_FORMAT, "header size %, expected 64", NUMS(h->header_bytes));
  }
  if (h->total_size != c->size) {
    return fail(c, SCOUT_ERR_FORMAT, "total size field % does not match the buffer size %",
                NUMS(h->total_size, c->size));
  }
  if (nn_model_crc32(0, c->base + 16, c->size - 16u) != h->crc32) {
    return fail(c, SCOUT_ERR_CHECKSUM, "CRC32 mismatch (file corrupted)", NO_NUMS);
  }
  if (h->flags != 0 || h->reserved[0] != 0 || h->reserved[1] != 0) {
    return fail(c, SCOUT_ERR_FORMAT, "header: reserved fields not zero", NO_NUMS);
  }
  return SCOUT_OK;
}

static scout_status_t check_header_counts(check_t *c) {
  const nn_model_header_t *h = c->h;
  if (h->num_tensors == 0 || h->num_tensors > NN_MAX_TENSORS) {
    return fail(c, h->num_tensors == 0 ? SCOUT_ERR_FORMAT : SCOUT_ERR_UNSUPPORTED,
                "header: tensor count % out of range 1..1024", NUMS(h->num_tensors));
  }
  if (h->num_layers == 0 || h->num_layers > NN_MAX_LAYERS) {
    return fail(c, h->num_layers == 0 ? SCOUT_ERR_FORMAT : SCOUT_ERR_UNSUPPORTED,
                "header: layer count % out of range 1..512", NUMS(h->num_layers));
  }
  return SCOUT_OK;
}

static scout_status_t check_header_tables(check_t *c) {
  const nn_model_header_t *h = c->h;
  if (!in_file(c, h->data_off, h->data_size, 4)) {
    return fail(c, SCOUT_ERR_FORMAT, "header: data area outside the file or misaligned", NO_NUMS);
  }
  if (!in_file(c, h->tensor_off, (uint64_t)h->num_tensors * NN_MODEL_TENSOR_BYTES, 4)) {
    return fail(c, SCOUT_ERR_FORMAT, "header: tensor table outside the file or misaligned",
                NO_NUMS);
  }
  if (!in_file(c, h->layer_off, (uint64_t)h->num_layers * NN_MODEL_LAYER_BYTES, 4)) {
    return fail(c, SCOUT_ERR_FORMAT, "header: layer table outside the file or misaligned", NO_NUMS);
  }
  if (!in_file(c, h->index_off, (uint64_t)h->num_index * 2u, 2)) {
    return fail(c, SCOUT_ERR_FORMAT, "header: index pool outside the file or misaligned", NO_NUMS);
  }
  if (!in_file(c, h->ssd_off, NN_MODEL_SSD_BYTES, 4)) {
    return fail(c, SCOUT_ERR_FORMAT, "header: SSD config outside the file or misaligned", NO_NUMS);
  }
  if (h->input_tensor >= h->num_tensors || h->box_tensor >= h->num_tensors ||
      h->score_tensor >= h->num_tensors) {
    return fail(c, SCOUT_ERR_FORMAT, "header: input/box/score tensor id out of range", NO_NUMS);
  }
  return SCOUT_OK;
}

// ---------------------------------------------------------------------------------------------
// Tensors.

// Type, rank and shape; *bytes gets the size the shape needs.
static scout_status_t check_tensor_shape(check_t *c, uint32_t i, uint64_t *bytes) {
  const nn_model_tensor_t *t = &c->t[i];
  if (t->dtype != NN_DTYPE_INT8 && t->dtype != NN_DTYPE_INT32) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "unknown dtype %", NUMS(t->dtype));
  }
  if (t->kind != NN_TENSOR_ACTIVATION && t->kind != NN_TENSOR_CONSTANT) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "unknown kind %", NUMS(t->kind));
  }
  if (t->rank < 1 || t->rank > 4) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "rank % out of range 1..4", NUMS(t->rank));
  }
  uint64_t elems = 1;
  for (uint32_t d = 0; d < 4; ++d) {
    int32_t v = t->dims[d];
    if (d < t->rank ? (v < 1 || v > NN_MAX_DIM) : v != 1) {
      return fail_tensor(c, i, SCOUT_ERR_FORMAT,
                         d < t->rank ? "dimension % is %, expected 1..65535"
                                     : "dimension % is %, expected 1 beyond the rank",
                         NUMS(d, v));
    }
    elems *= (uint64_t)v;
  }
  *bytes = elems * (t->dtype == NN_DTYPE_INT32 ? 4u : 1u);
  if (*bytes > 0x7FFFFFFFu) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "larger than 2 GB", NO_NUMS);
  }
  return SCOUT_OK;
}

static scout_status_t check_tensor_quant(check_t *c, uint32_t i) {
  const nn_model_tensor_t *t = &c->t[i];
  if (t->quant_axis != 0xFFu && t->quant_axis >= t->rank) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "quantization axis % beyond the rank",
                       NUMS(t->quant_axis));
  }
  if (t->dtype == NN_DTYPE_INT8 ? (t->zero_point < -128 || t->zero_point > 127)
                                : t->zero_point != 0) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT,
                       t->dtype == NN_DTYPE_INT8 ? "zero point % outside -128..127"
                                                 : "zero point %, expected 0 for int32",
                       NUMS(t->zero_point));
  }
  if (t->reserved != 0) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "reserved field not zero", NO_NUMS);
  }
  return SCOUT_OK;
}

static scout_status_t check_constant(check_t *c, uint32_t i, uint64_t bytes) {
  const nn_model_tensor_t *t = &c->t[i];
  if (t->data_size != bytes) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "data size %, shape needs %",
                       NUMS(t->data_size, (int64_t)bytes));
  }
  if (!in_data(c, t->data_off, t->data_size, 4)) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT,
                       "data offset % outside the data area or not 4-aligned", NUMS(t->data_off));
  }
  if (t->dtype == NN_DTYPE_INT8 && t->zero_point != 0) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "int8 weights must be symmetric (zero point 0)",
                       NO_NUMS);
  }
  return SCOUT_OK;
}

static scout_status_t check_activation(check_t *c, uint32_t i) {
  const nn_model_tensor_t *t = &c->t[i];
  if (t->dtype != NN_DTYPE_INT8) {
    return fail_tensor(c, i, SCOUT_ERR_UNSUPPORTED, "activations must be int8", NO_NUMS);
  }
  if (t->data_off != 0 || t->data_size != 0) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "an activation has data bytes", NO_NUMS);
  }
  if (t->scale_count != 1) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "activations need exactly one scale", NO_NUMS);
  }
  return SCOUT_OK;
}

static scout_status_t check_tensor_scales(check_t *c, uint32_t i) {
  const nn_model_tensor_t *t = &c->t[i];
  if (t->scale_count > 1 &&
      (t->quant_axis == 0xFFu || (uint32_t)t->dims[t->quant_axis] != t->scale_count)) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "scale count % does not match the quantized axis",
                       NUMS(t->scale_count));
  }
  if (t->scale_count == 0) {
    if (t->scale_off != 0 || t->scale_bits != 0) {
      return fail_tensor(c, i, SCOUT_ERR_FORMAT, "scale fields set without scales", NO_NUMS);
    }
    return SCOUT_OK;
  }
  if (!in_data(c, t->scale_off, (uint64_t)t->scale_count * 4u, 4)) {
    return fail_tensor(c, i, SCOUT_ERR_FORMAT, "scales outside the data area or not 4-aligned",
                       NO_NUMS);
  }
  for (uint32_t k = 0; k < t->scale_count; ++k) {
    uint32_t bits = rd32(c->base + t->scale_off + 4u * k);
    if (!float_positive(bits)) {
      return fail_tensor(c, i, SCOUT_ERR_FORMAT, "scale % is not a positive finite number",
                         NUMS(k));
    }
    if (k == 0 && bits != t->scale_bits) {
      return fail_tensor(c, i, SCOUT_ERR_FORMAT, "scale field differs from the first stored scale",
                         NO_NUMS);
    }
  }
  return SCOUT_OK;
}

static scout_status_t check_tensor(check_t *c, uint32_t i) {
  uint64_t bytes = 0;
  scout_status_t st;
  if ((st = check_tensor_shape(c, i, &bytes)) != SCOUT_OK ||
      (st = check_tensor_quant(c, i)) != SCOUT_OK) {
    return st;
  }
  st = c->t[i].kind == NN_TENSOR_CONSTANT ? check_constant(c, i, bytes) : check_activation(c, i);
  return st != SCOUT_OK ? st : check_tensor_scales(c, i);
}

// ---------------------------------------------------------------------------------------------
// Checks shared by the per-op checks.

// Tensor `id` of layer `li` in the given role ("input", "weights", ...) exists and has the kind
// and dtype the op needs, and its rank (0: any).
static scout_status_t want_tensor(check_t *c, uint32_t li, uint32_t id, const char *role,
                                  uint32_t kind, uint32_t dtype, uint32_t rank) {
  const scout_status_t st = SCOUT_ERR_FORMAT;
  // The role is text in the middle of the message: it is written in several appends (no
  // template buffer on the loader's stack).
  if (id >= c->h->num_tensors) {
    (void)fail_layer(c, li, st, role, NO_NUMS);
    return fail(c, st, " tensor id % out of range", NUMS(id));
  }
  const nn_model_tensor_t *t = &c->t[id];
  if (t->kind == kind && t->dtype == dtype && (rank == 0 || t->rank == rank)) {
    return SCOUT_OK;
  }
  (void)fail_layer(c, li, st, role, NO_NUMS);
  (void)fail(c, st, " tensor % has kind %, dtype %, rank %", NUMS(id, t->kind, t->dtype, t->rank));
  (void)fail(c, st,
             kind == NN_TENSOR_CONSTANT ? ", expected a constant" : ", expected an activation",
             NO_NUMS);
  return fail(c, st, rank != 0 ? " of dtype % and the rank of the op" : " of dtype %", NUMS(dtype));
}

static scout_status_t check_requant_entries(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  uint32_t n = l->requant_count;
  for (uint32_t k = 0; k < n; ++k) {
    int32_t mult = (int32_t)rd32(c->base + l->requant_off + 4u * k);
    int32_t shift = (int32_t)rd32(c->base + l->requant_off + 4u * (n + k));
    if (!(mult == 0 || mult >= (1 << 30)) || shift < -31 || shift > 30) {
      return fail_layer(c, li, SCOUT_ERR_FORMAT,
                        "requant entry % (multiplier %, shift %) outside [2^30, 2^31) x [-31, 30]",
                        NUMS(k, mult, shift));
    }
    if (l->op == NN_OP_ADD && shift > 0) {
      return fail_layer(c, li, SCOUT_ERR_FORMAT, "ADD requant shifts must be <= 0", NO_NUMS);
    }
  }
  return SCOUT_OK;
}

// The layer has `expected` requant pairs (multipliers, then shifts) in the data area.
static scout_status_t check_requant(check_t *c, uint32_t li, uint32_t expected) {
  const nn_model_layer_t *l = &c->l[li];
  if (l->requant_count != expected) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "requant count %, expected %",
                      NUMS(l->requant_count, expected));
  }
  if (expected == 0) {
    return l->requant_off != 0
               ? fail_layer(c, li, SCOUT_ERR_FORMAT, "requant offset set without pairs", NO_NUMS)
               : SCOUT_OK;
  }
  if (!in_data(c, l->requant_off, (uint64_t)expected * 8u, 4)) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT,
                      "requant pairs outside the data area or not 4-aligned", NO_NUMS);
  }
  return check_requant_entries(c, li);
}

// ---------------------------------------------------------------------------------------------
// CONV_2D and DEPTHWISE_CONV_2D.

static int64_t conv_out(int64_t in, int64_t pad_a, int64_t pad_b, int64_t k, int64_t s) {
  int64_t span = in + pad_a + pad_b - k;
  return span < 0 ? -1 : span / s + 1;
}

// SAME padding as TensorFlow computes it: total = max((out - 1) * s + k - in, 0), the smaller
// half before.
static void same_pads(int64_t in, int64_t k, int64_t s, int64_t *before, int64_t *after) {
  int64_t out = (in + s - 1) / s;
  int64_t total = (out - 1) * s + k - in;
  if (total < 0) {
    total = 0;
  }
  *before = total / 2;
  *after = total - total / 2;
}

// Input, weights, output (all 4-D) and the optional bias [Cout].
static scout_status_t check_conv_tensors(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  scout_status_t st;
  if ((st = want_tensor(c, li, c->index[l->input_index], "input", NN_TENSOR_ACTIVATION,
                        NN_DTYPE_INT8, 4)) != SCOUT_OK ||
      (st = want_tensor(c, li, l->weights, "weights", NN_TENSOR_CONSTANT, NN_DTYPE_INT8, 4)) !=
          SCOUT_OK ||
      (st = want_tensor(c, li, l->output, "output", NN_TENSOR_ACTIVATION, NN_DTYPE_INT8, 4)) !=
          SCOUT_OK) {
    return st;
  }
  if (l->bias == NN_NO_TENSOR) {
    return SCOUT_OK;
  }
  if ((st = want_tensor(c, li, l->bias, "bias", NN_TENSOR_CONSTANT, NN_DTYPE_INT32, 1)) !=
      SCOUT_OK) {
    return st;
  }
  int64_t cout = c->t[l->output].dims[3];
  if (c->t[l->bias].dims[0] != cout) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "bias has % entries, output has % channels",
                      NUMS(c->t[l->bias].dims[0], cout));
  }
  return SCOUT_OK;
}

// Batch, kernel, stride and dilation.
static scout_status_t check_conv_window(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  if (layer_input(c, l, 0)->dims[0] != 1 || c->t[l->output].dims[0] != 1) {
    return fail_layer(c, li, SCOUT_ERR_UNSUPPORTED, "batch size must be 1", NO_NUMS);
  }
  if (l->kernel_h < 1 || l->kernel_h > 15 || l->kernel_w < 1 || l->kernel_w > 15) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "kernel %x% outside 1..15",
                      NUMS(l->kernel_h, l->kernel_w));
  }
  if (l->stride_h < 1 || l->stride_h > 4 || l->stride_w < 1 || l->stride_w > 4) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "stride %x% outside 1..4",
                      NUMS(l->stride_h, l->stride_w));
  }
  if (l->dilation_h != 1 || l->dilation_w != 1) {
    return fail_layer(c, li, SCOUT_ERR_UNSUPPORTED, "dilation other than 1", NO_NUMS);
  }
  return SCOUT_OK;
}

// Weights [1, Kh, Kw, C] with C = input = output channels.
static scout_status_t check_depthwise_weights(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  const nn_model_tensor_t *w = &c->t[l->weights];
  int32_t cout = c->t[l->output].dims[3];
  if (l->depth_multiplier != 1) {
    return fail_layer(c, li, SCOUT_ERR_UNSUPPORTED, "depth multiplier % (only 1 is supported)",
                      NUMS(l->depth_multiplier));
  }
  if (w->dims[0] != 1 || w->dims[1] != l->kernel_h || w->dims[2] != l->kernel_w ||
      w->dims[3] != cout || layer_input(c, l, 0)->dims[3] != cout) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT,
                      "weights shape is not [1, Kh, Kw, C] with C = input = output channels",
                      NO_NUMS);
  }
  return SCOUT_OK;
}

// Weights [Cout, Kh, Kw, Cin].
static scout_status_t check_dense_weights(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  const nn_model_tensor_t *w = &c->t[l->weights];
  if (l->depth_multiplier != 0) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "depth multiplier set on a convolution", NO_NUMS);
  }
  if (w->dims[0] != c->t[l->output].dims[3] || w->dims[1] != l->kernel_h ||
      w->dims[2] != l->kernel_w || w->dims[3] != layer_input(c, l, 0)->dims[3]) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "weights shape is not [Cout, Kh, Kw, Cin]", NO_NUMS);
  }
  return SCOUT_OK;
}

// Padding scheme, the explicit pads it resolves to and the output size they give.
static scout_status_t check_conv_padding(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  const nn_model_tensor_t *in = layer_input(c, l, 0);
  const nn_model_tensor_t *out = &c->t[l->output];
  if (l->padding != NN_PADDING_SAME && l->padding != NN_PADDING_VALID) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "padding % is neither SAME (0) nor VALID (1)",
                      NUMS(l->padding));
  }
  int64_t pt = 0, pb = 0, pl = 0, pr = 0;
  if (l->padding == NN_PADDING_SAME) {
    same_pads(in->dims[1], l->kernel_h, l->stride_h, &pt, &pb);
    same_pads(in->dims[2], l->kernel_w, l->stride_w, &pl, &pr);
  }
  if (l->pad_top != pt || l->pad_bottom != pb || l->pad_left != pl || l->pad_right != pr) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "explicit pads do not match the padding scheme",
                      NO_NUMS);
  }
  int64_t ho = conv_out(in->dims[1], pt, pb, l->kernel_h, l->stride_h);
  int64_t wo = conv_out(in->dims[2], pl, pr, l->kernel_w, l->stride_w);
  if (out->dims[1] != ho || out->dims[2] != wo) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "output is %x%, the convolution gives %x%",
                      NUMS(out->dims[1], out->dims[2], ho, wo));
  }
  return SCOUT_OK;
}

static scout_status_t check_conv(check_t *c, uint32_t li, int depthwise) {
  const nn_model_layer_t *l = &c->l[li];
  scout_status_t st;
  if ((st = check_conv_tensors(c, li)) != SCOUT_OK || (st = check_conv_window(c, li)) != SCOUT_OK ||
      (st = depthwise ? check_depthwise_weights(c, li) : check_dense_weights(c, li)) != SCOUT_OK) {
    return st;
  }
  uint32_t cout = (uint32_t)c->t[l->output].dims[3];
  uint32_t scales = c->t[l->weights].scale_count;
  if (scales != 1 && scales != cout) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "weights need 1 or Cout scales", NO_NUMS);
  }
  if ((st = check_conv_padding(c, li)) != SCOUT_OK) {
    return st;
  }
  if (l->num_inputs != 1 || l->param0 != 0 || l->param1 != 0) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "needs 1 input and zero params", NO_NUMS);
  }
  return check_requant(c, li, cout);
}

static scout_status_t check_conv_2d(check_t *c, uint32_t li) {
  return check_conv(c, li, 0);
}

static scout_status_t check_depthwise_conv_2d(check_t *c, uint32_t li) {
  return check_conv(c, li, 1);
}

// ---------------------------------------------------------------------------------------------
// The other ops: shared fields first, then the op's own rules.

// Which of the optional layer fields an op uses; the others must be unset.
enum { USES_PADS = 1, USES_INPUTS = 2, USES_PARAM0 = 4 };

static scout_status_t check_plain_tensors(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  scout_status_t st =
      want_tensor(c, li, l->output, "output", NN_TENSOR_ACTIVATION, NN_DTYPE_INT8, 0);
  for (uint32_t k = 0; k < l->num_inputs && st == SCOUT_OK; ++k) {
    st = want_tensor(c, li, c->index[l->input_index + k], "input", NN_TENSOR_ACTIVATION,
                     NN_DTYPE_INT8, 0);
  }
  return st;
}

static scout_status_t check_plain(check_t *c, uint32_t li, uint32_t uses) {
  const nn_model_layer_t *l = &c->l[li];
  scout_status_t st = check_plain_tensors(c, li);
  if (st != SCOUT_OK) {
    return st;
  }
  int conv_fields = l->kernel_h | l->kernel_w | l->stride_h | l->stride_w | l->dilation_h |
                    l->dilation_w | l->depth_multiplier | l->padding;
  if (l->weights != NN_NO_TENSOR || l->bias != NN_NO_TENSOR || conv_fields != 0 || l->param1 != 0) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "convolution fields set on a non-convolution layer",
                      NO_NUMS);
  }
  if (!(uses & USES_PADS) && (l->pad_top | l->pad_bottom | l->pad_left | l->pad_right) != 0) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "pads set on a layer that does not pad", NO_NUMS);
  }
  if (!(uses & USES_INPUTS) && l->num_inputs != 1) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "has % inputs, expected 1", NUMS(l->num_inputs));
  }
  if (!(uses & USES_PARAM0) && l->param0 != 0) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "param0 set on an op without parameters", NO_NUMS);
  }
  return SCOUT_OK;
}

static scout_status_t check_add(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  scout_status_t st = check_plain(c, li, USES_INPUTS | USES_PARAM0);
  if (st != SCOUT_OK) {
    return st;
  }
  if (l->num_inputs != 2) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "needs 2 inputs", NO_NUMS);
  }
  const nn_model_tensor_t *out = &c->t[l->output];
  if (!same_shape(layer_input(c, l, 0), out) || !same_shape(layer_input(c, l, 1), out)) {
    return fail_layer(c, li, SCOUT_ERR_UNSUPPORTED,
                      "inputs and output differ in shape (no broadcasting)", NO_NUMS);
  }
  if (l->param0 < 0 || l->param0 > 24) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "left shift % outside 0..24", NUMS(l->param0));
  }
  return check_requant(c, li, 3);
}

static scout_status_t check_pad(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  scout_status_t st = check_plain(c, li, USES_PADS);
  if (st != SCOUT_OK) {
    return st;
  }
  const nn_model_tensor_t *in = layer_input(c, l, 0);
  const nn_model_tensor_t *out = &c->t[l->output];
  if (in->rank != 4 || out->rank != 4 || l->pad_top < 0 || l->pad_bottom < 0 || l->pad_left < 0 ||
      l->pad_right < 0) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "needs 4-D tensors and non-negative pads", NO_NUMS);
  }
  if (out->dims[0] != in->dims[0] || out->dims[3] != in->dims[3] ||
      out->dims[1] != in->dims[1] + l->pad_top + l->pad_bottom ||
      out->dims[2] != in->dims[2] + l->pad_left + l->pad_right) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "output shape is not the input shape plus the pads",
                      NO_NUMS);
  }
  if (!same_quant(in, out)) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "input and output quantization differ", NO_NUMS);
  }
  return check_requant(c, li, 0);
}

static scout_status_t check_reshape(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  scout_status_t st = check_plain(c, li, 0);
  if (st != SCOUT_OK) {
    return st;
  }
  const nn_model_tensor_t *in = layer_input(c, l, 0);
  const nn_model_tensor_t *out = &c->t[l->output];
  if (nn_model_tensor_elems(in) != nn_model_tensor_elems(out) || !same_quant(in, out)) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "element count or quantization changes", NO_NUMS);
  }
  return check_requant(c, li, 0);
}

// Input k of a concatenation: the output's rank, dimensions and quantization except along the
// axis.
static scout_status_t check_concat_input(check_t *c, uint32_t li, uint32_t k) {
  const nn_model_layer_t *l = &c->l[li];
  const nn_model_tensor_t *x = layer_input(c, l, k);
  const nn_model_tensor_t *out = &c->t[l->output];
  if (x->rank != out->rank) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "inputs differ in rank", NO_NUMS);
  }
  for (int32_t d = 0; d < 4; ++d) {
    if (d != l->param0 && x->dims[d] != out->dims[d]) {
      return fail_layer(c, li, SCOUT_ERR_FORMAT, "input % differs from the output in dimension %",
                        NUMS(k, d));
    }
  }
  if (!same_quant(x, out)) {
    return fail_layer(c, li, SCOUT_ERR_UNSUPPORTED,
                      "input % has another quantization than the output", NUMS(k));
  }
  return SCOUT_OK;
}

static scout_status_t check_concatenation(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  const nn_model_tensor_t *out = &c->t[l->output];
  scout_status_t st = check_plain(c, li, USES_INPUTS | USES_PARAM0);
  if (st != SCOUT_OK) {
    return st;
  }
  if (l->num_inputs < 1 || l->num_inputs > NN_MAX_INPUTS) {
    return fail_layer(c, li, SCOUT_ERR_UNSUPPORTED, "has % inputs (1..16 supported)",
                      NUMS(l->num_inputs));
  }
  if (l->param0 < 0 || l->param0 >= out->rank) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "axis % outside the rank", NUMS(l->param0));
  }
  int64_t sum = 0;
  for (uint32_t k = 0; k < l->num_inputs; ++k) {
    if ((st = check_concat_input(c, li, k)) != SCOUT_OK) {
      return st;
    }
    sum += layer_input(c, l, k)->dims[l->param0];
  }
  if (sum != out->dims[l->param0]) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "inputs do not add up to the output along the axis",
                      NO_NUMS);
  }
  return check_requant(c, li, 0);
}

static scout_status_t check_logistic(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  scout_status_t st = check_plain(c, li, USES_PARAM0);
  if (st != SCOUT_OK) {
    return st;
  }
  if (!same_shape(layer_input(c, l, 0), &c->t[l->output])) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "input and output differ in shape", NO_NUMS);
  }
  if (l->param0 < 0 || !in_data(c, (uint32_t)l->param0, 256, 4)) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT,
                      "table offset outside the data area or not 4-aligned", NO_NUMS);
  }
  return check_requant(c, li, 0);
}

static scout_status_t check_quantize(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  scout_status_t st = check_plain(c, li, 0);
  if (st != SCOUT_OK) {
    return st;
  }
  if (!same_shape(layer_input(c, l, 0), &c->t[l->output])) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "input and output differ in shape", NO_NUMS);
  }
  return check_requant(c, li, 1);
}

typedef scout_status_t (*check_op_fn)(check_t *c, uint32_t li);

static const check_op_fn op_checks[NN_OP_COUNT] = {
    [NN_OP_CONV_2D] = check_conv_2d,   [NN_OP_DEPTHWISE_CONV_2D] = check_depthwise_conv_2d,
    [NN_OP_ADD] = check_add,           [NN_OP_PAD] = check_pad,
    [NN_OP_RESHAPE] = check_reshape,   [NN_OP_CONCATENATION] = check_concatenation,
    [NN_OP_LOGISTIC] = check_logistic, [NN_OP_QUANTIZE] = check_quantize,
};

// ---------------------------------------------------------------------------------------------
// Layers in execution order.

// Fields every layer has: op, reserved fields, input range in the index pool, clamp.
static scout_status_t check_layer_fields(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  if (l->op < 1 || l->op >= NN_OP_COUNT) {
    return fail(c, SCOUT_ERR_UNSUPPORTED, "layer %: unknown op %", NUMS(li, l->op));
  }
  if (l->reserved0 != 0 || l->reserved1 != 0 || l->reserved[0] != 0 || l->reserved[1] != 0 ||
      l->reserved[2] != 0 || l->reserved[3] != 0) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "reserved fields not zero", NO_NUMS);
  }
  if (l->num_inputs < 1 || (uint32_t)l->input_index + l->num_inputs > c->h->num_index) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "inputs outside the index pool", NO_NUMS);
  }
  if (l->act_min > l->act_max) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "activation clamp has min > max", NO_NUMS);
  }
  return SCOUT_OK;
}

// The inputs exist and are produced before, the output is a new tensor.
static scout_status_t check_layer_dataflow(check_t *c, uint32_t li) {
  const nn_model_layer_t *l = &c->l[li];
  for (uint32_t k = 0; k < l->num_inputs; ++k) {
    uint32_t id = c->index[l->input_index + k];
    if (id >= c->h->num_tensors) {
      return fail_layer(c, li, SCOUT_ERR_FORMAT, "input tensor id % out of range", NUMS(id));
    }
    if (!is_ready(c, id)) {
      return fail_layer(c, li, SCOUT_ERR_FORMAT, "input tensor % is used before it is produced",
                        NUMS(id));
    }
  }
  if (l->output >= c->h->num_tensors) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT, "output tensor id % out of range", NUMS(l->output));
  }
  if (is_ready(c, l->output)) {
    return fail_layer(c, li, SCOUT_ERR_FORMAT,
                      "output tensor % is written twice (or is a constant / the input)",
                      NUMS(l->output));
  }
  return SCOUT_OK;
}

static scout_status_t check_op(check_t *c, uint32_t li) {
  uint32_t op = c->l[li].op;
  check_op_fn check = op < NN_OP_COUNT ? op_checks[op] : NULL;
  if (check == NULL) {
    return fail_layer(c, li, SCOUT_ERR_UNSUPPORTED, "unknown op", NO_NUMS);
  }
  return check(c, li);
}

// Constants and the input have values before the first layer.
static scout_status_t check_graph_input(check_t *c) {
  const nn_model_header_t *h = c->h;
  memset(c->ready, 0, sizeof(c->ready));
  for (uint32_t i = 0; i < h->num_tensors; ++i) {
    if (c->t[i].kind == NN_TENSOR_CONSTANT) {
      set_ready(c, i);
    }
  }
  const nn_model_tensor_t *in = &c->t[h->input_tensor];
  if (in->kind != NN_TENSOR_ACTIVATION || in->rank != 4 || in->dims[0] != 1) {
    return fail(c, SCOUT_ERR_FORMAT, "header: input tensor is not an activation [1, H, W, C]",
                NO_NUMS);
  }
  set_ready(c, h->input_tensor);
  return SCOUT_OK;
}

static scout_status_t check_graph_outputs(check_t *c) {
  const nn_model_header_t *h = c->h;
  uint16_t outs[2] = {h->box_tensor, h->score_tensor};
  for (uint32_t k = 0; k < 2; ++k) {
    if (outs[k] == h->input_tensor || c->t[outs[k]].kind != NN_TENSOR_ACTIVATION ||
        !is_ready(c, outs[k])) {
      return fail(c, SCOUT_ERR_FORMAT,
                  k == 0 ? "header: box tensor is not produced by a layer"
                         : "header: score tensor is not produced by a layer",
                  NO_NUMS);
    }
  }
  return SCOUT_OK;
}

static scout_status_t check_layers(check_t *c) {
  scout_status_t st = check_graph_input(c);
  for (uint32_t li = 0; li < c->h->num_layers && st == SCOUT_OK; ++li) {
    if ((st = check_layer_fields(c, li)) == SCOUT_OK &&
        (st = check_layer_dataflow(c, li)) == SCOUT_OK && (st = check_op(c, li)) == SCOUT_OK) {
      set_ready(c, c->l[li].output);
    }
  }
  return st != SCOUT_OK ? st : check_graph_outputs(c);
}

// ---------------------------------------------------------------------------------------------
// SSD post-processing config.

static const nn_model_ssd_t *ssd_config(const check_t *c) {
  return (const nn_model_ssd_t *)(const void *)(c->base + c->h->ssd_off);
}

// The box tensor [1, N, 4], the class count and the flags.
static scout_status_t check_ssd_classes(check_t *c) {
  const nn_model_ssd_t *s = ssd_config(c);
  const nn_model_tensor_t *box = &c->t[c->h->box_tensor];
  if (box->rank != 3 || box->dims[0] != 1 || box->dims[2] != 4) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: box tensor is not [1, N, 4]", NO_NUMS);
  }
  if (s->num_classes < 1 || s->scores_are_logits > 1 || s->class_offset > 1 ||
      s->reduce_lowest > 1 || s->reserved0 != 0) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: class count >= 1 and 0/1 flags expected", NO_NUMS);
  }
  if (s->num_classes > NN_MAX_SSD_CLASSES) {
    return fail(c, SCOUT_ERR_UNSUPPORTED, "ssd: % classes (at most 16 supported)",
                NUMS(s->num_classes));
  }
  return SCOUT_OK;
}

// The score tensor, the anchor count and the image size match the config.
static scout_status_t check_ssd_outputs(check_t *c) {
  const nn_model_ssd_t *s = ssd_config(c);
  const nn_model_tensor_t *box = &c->t[c->h->box_tensor];
  const nn_model_tensor_t *score = &c->t[c->h->score_tensor];
  const nn_model_tensor_t *in = &c->t[c->h->input_tensor];
  if (score->rank != 3 || score->dims[0] != 1 || score->dims[1] != box->dims[1] ||
      score->dims[2] != s->num_classes + s->class_offset) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: score tensor is not [1, N, class offset + classes]",
                NO_NUMS);
  }
  if (s->num_anchors != (uint32_t)box->dims[1]) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: % anchors for % boxes",
                NUMS(s->num_anchors, box->dims[1]));
  }
  if (s->max_detections < 1 || s->max_detections > 100) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: max detections % outside 1..100",
                NUMS(s->max_detections));
  }
  if (s->image_h != in->dims[1] || s->image_w != in->dims[2]) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: image size differs from the input tensor", NO_NUMS);
  }
  return SCOUT_OK;
}

// Box coder scales, thresholds, reserved fields.
static scout_status_t check_ssd_coder(check_t *c) {
  const nn_model_ssd_t *s = ssd_config(c);
  for (uint32_t k = 0; k < 4; ++k) {
    if (s->scale_q16[k] <= 0) {
      return fail(c, SCOUT_ERR_FORMAT, "ssd: box coder scales must be positive", NO_NUMS);
    }
  }
  if (s->score_threshold_q16 < 0 || s->score_threshold_q16 > 65536) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: score threshold outside [0, 1]", NO_NUMS);
  }
  if (s->iou_threshold_q16 <= 0 || s->iou_threshold_q16 > 65536) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: IoU threshold outside (0, 1]", NO_NUMS);
  }
  if (s->reserved != 0) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: reserved fields not zero", NO_NUMS);
  }
  return SCOUT_OK;
}

// The `n` bytes of the label blob: exactly `classes` names, each 1..31 printable ASCII bytes
// and a NUL, nothing after the last one (so nn_model_label can walk it with strlen).
static scout_status_t check_label_names(check_t *c, const uint8_t *p, uint32_t n,
                                        uint32_t classes) {
  uint32_t k = 0;    // names completed so far
  uint32_t len = 0;  // bytes of the current name
  for (uint32_t i = 0; i < n; ++i) {
    if (p[i] == 0) {
      if (len == 0) {
        return fail(c, SCOUT_ERR_FORMAT, "ssd: label % is empty", NUMS(k));
      }
      ++k;
      len = 0;
    } else if (p[i] < 0x20u || p[i] > 0x7Eu) {
      return fail(c, SCOUT_ERR_FORMAT,
                  "ssd: label % has the non-printable byte % (printable ASCII only)",
                  NUMS(k, p[i]));
    } else if (++len > NN_MAX_LABEL_BYTES) {
      return fail(c, SCOUT_ERR_FORMAT, "ssd: label % is longer than 31 bytes", NUMS(k));
    }
  }
  if (len != 0) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: label % is not NUL-terminated", NUMS(k));
  }
  if (k != classes) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: % labels for % classes", NUMS(k, classes));
  }
  return SCOUT_OK;
}

// Optional class names: both fields 0 (none), or a label blob inside the data area.
static scout_status_t check_ssd_labels(check_t *c) {
  const nn_model_ssd_t *s = ssd_config(c);
  if (s->labels_off == 0 && s->labels_size == 0) {
    return SCOUT_OK;
  }
  if (s->labels_off == 0 || s->labels_size == 0) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: label offset and size must both be 0 or both be set",
                NO_NUMS);
  }
  if (!in_data(c, s->labels_off, s->labels_size, 1)) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: labels (% bytes at %) outside the data area",
                NUMS(s->labels_size, s->labels_off));
  }
  if (s->labels_size > NN_MAX_SSD_CLASSES * (NN_MAX_LABEL_BYTES + 1u)) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: label blob of % bytes (at most 512)",
                NUMS(s->labels_size));
  }
  return check_label_names(c, c->base + s->labels_off, s->labels_size, s->num_classes);
}

// Stored anchors: num_anchors x {yc, xc, h, w} with positive sizes.
static scout_status_t check_ssd_anchor_table(check_t *c) {
  const nn_model_ssd_t *s = ssd_config(c);
  if (!in_data(c, s->anchors_off, (uint64_t)s->num_anchors * 16u, 4)) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: anchors outside the data area or not 4-aligned",
                NO_NUMS);
  }
  for (uint32_t k = 0; k < s->num_anchors; ++k) {
    int32_t h = (int32_t)rd32(c->base + s->anchors_off + 16u * k + 8u);
    int32_t w = (int32_t)rd32(c->base + s->anchors_off + 16u * k + 12u);
    if (h <= 0 || w <= 0) {
      return fail(c, SCOUT_ERR_FORMAT, "ssd: anchor % has a non-positive size", NUMS(k));
    }
  }
  return SCOUT_OK;
}

// Generator scales and aspect ratios.
static scout_status_t check_ssd_generator(check_t *c) {
  const nn_model_ssd_t *s = ssd_config(c);
  if (s->num_layers < 1 || s->num_layers > NN_MAX_SSD_LAYERS || s->num_aspects < 1 ||
      s->num_aspects > NN_MAX_SSD_ASPECTS) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: generator needs 1..8 layers and 1..8 aspect ratios",
                NO_NUMS);
  }
  if (s->min_scale_q16 <= 0 || s->max_scale_q16 < s->min_scale_q16 || s->interpolated_q16 < 0 ||
      s->base_anchor_q16[0] <= 0 || s->base_anchor_q16[1] <= 0) {
    return fail(c, SCOUT_ERR_FORMAT, "ssd: anchor scales must satisfy 0 < min <= max, base > 0",
                NO_NUMS);
  }
  for (uint32_t k = 0; k < NN_MAX_SSD_ASPECTS; ++k) {
    if (k < s->num_aspects ? s->aspects_q16[k] <= 0 : s->aspects_q16[k] != 0) {
      return fail(c, SCOUT_ERR_FORMAT, "ssd: aspect ratios must be positive (unused ones 0)",
                  NO_NUMS);
    }
  }
  return SCOUT_OK;
}

// Generated anchors: the feature-map grids must give exactly num_anchors anchors.
static scout_status_t check_ssd_grids(check_t *c) {
  const nn_model_ssd_t *s = ssd_config(c);
  uint64_t n = 0;
  for (uint32_t k = 0; k < NN_MAX_SSD_LAYERS; ++k) {
    if (k < s->num_layers ? (s->grid_h[k] == 0 || s->grid_w[k] == 0)
                          : (s->grid_h[k] | s->grid_w[k]) != 0) {
      return fail(c, SCOUT_ERR_FORMAT, "ssd: feature-map grid sizes must be 1..255 (unused ones 0)",
                  NO_NUMS);
    }
    if (k < s->num_layers) {
      uint32_t per_cell =
          (k == 0 && s->reduce_lowest) ? 3u : s->num_aspects + (s->interpolated_q16 > 0 ? 1u : 0u);
      n += (uint64_t)s->grid_h[k] * s->grid_w[k] * per_cell;
    }
  }
  if (n != s->num_anchors) {
    return fail(c, SCOUT_ERR_FORMAT,
                "ssd: the anchor generator gives % anchors, the outputs have %",
                NUMS((int64_t)n, s->num_anchors));
  }
  return SCOUT_OK;
}

static scout_status_t check_ssd(check_t *c) {
  scout_status_t st;
  if ((st = check_ssd_classes(c)) != SCOUT_OK || (st = check_ssd_outputs(c)) != SCOUT_OK ||
      (st = check_ssd_coder(c)) != SCOUT_OK || (st = check_ssd_labels(c)) != SCOUT_OK) {
    return st;
  }
  if (ssd_config(c)->anchors_off != 0) {
    return check_ssd_anchor_table(c);
  }
  if ((st = check_ssd_generator(c)) != SCOUT_OK) {
    return st;
  }
  return check_ssd_grids(c);
}

// ---------------------------------------------------------------------------------------------
// Loader.

// The buffer itself: given, aligned, of a plausible size.
static scout_status_t check_buffer(check_t *c, const void *data, size_t size) {
  if (((uintptr_t)data & 3u) != 0) {
    return fail(c, SCOUT_ERR_ARG, "model buffer is not 4-byte aligned", NO_NUMS);
  }
  if (size < NN_MODEL_HEADER_BYTES + NN_MODEL_SSD_BYTES) {
    return fail(c, SCOUT_ERR_FORMAT, "file too short (% bytes)", NUMS((int64_t)size));
  }
  if (size > 0x7FFFFFFFu) {
    return fail(c, SCOUT_ERR_FORMAT, "file larger than 2 GB", NO_NUMS);
  }
  c->base = (const uint8_t *)data;
  c->size = (uint32_t)size;
  c->h = (const nn_model_header_t *)data;
  return SCOUT_OK;
}

static scout_status_t check_tensors(check_t *c) {
  c->t = (const nn_model_tensor_t *)(const void *)(c->base + c->h->tensor_off);
  c->l = (const nn_model_layer_t *)(const void *)(c->base + c->h->layer_off);
  c->index = (const uint16_t *)(const void *)(c->base + c->h->index_off);
  scout_status_t st = SCOUT_OK;
  for (uint32_t i = 0; i < c->h->num_tensors && st == SCOUT_OK; ++i) {
    st = check_tensor(c, i);
  }
  return st;
}

scout_status_t nn_model_load(nn_model_t *model, const void *data, size_t size, char *msg,
                             size_t msg_size) {
  check_t c;
  nn_msg_init(&c.msg, msg, msg_size);
  if (model == NULL || data == NULL) {
    return fail(&c, SCOUT_ERR_ARG, "no model buffer", NO_NUMS);
  }
  memset(model, 0, sizeof(*model));
  scout_status_t st;
  if ((st = check_buffer(&c, data, size)) != SCOUT_OK ||
      (st = check_header_ident(&c)) != SCOUT_OK || (st = check_header_counts(&c)) != SCOUT_OK ||
      (st = check_header_tables(&c)) != SCOUT_OK || (st = check_tensors(&c)) != SCOUT_OK ||
      (st = check_layers(&c)) != SCOUT_OK || (st = check_ssd(&c)) != SCOUT_OK) {
    return st;
  }
  model->base = c.base;
  model->size = c.size;
  model->header = c.h;
  model->tensors = c.t;
  model->layers = c.l;
  model->index = c.index;
  model->ssd = ssd_config(&c);
  model->labels =
      model->ssd->labels_off != 0 ? (const char *)(c.base + model->ssd->labels_off) : NULL;
  return SCOUT_OK;
}
