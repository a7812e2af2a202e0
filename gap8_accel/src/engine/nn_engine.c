#include "nn/nn_engine.h"

#include <string.h>

#include "nn/nn_add.h"
#include "nn/nn_cluster.h"
#include "nn/nn_concat.h"
#include "nn/nn_conv1x1.h"
#include "nn/nn_conv2d.h"
#include "nn/nn_conv_gray.h"
#include "nn/nn_depthwise_conv2d.h"
#include "nn/nn_logistic.h"
#include "nn/nn_pad.h"
#include "nn/nn_quantize.h"
#include "nn_msg.h"
#include "nn_tile.h"

static size_t align16(size_t v) {
  return (v + 15u) & ~(size_t)15u;
}

nn_engine_options_t nn_engine_options_default(void) {
  nn_engine_options_t o;
  o.kernels = NN_KERNELS_AUTO;
  o.path = NN_PATH_REFERENCE;
  o.gray_input = 0;
  o.fuse = 1;
  o.parallel_min_work = NN_ENGINE_PARALLEL_MIN_WORK;
  return o;
}

static nn_dims_t dims_of(const nn_model_tensor_t *t) {
  nn_dims_t d;
  d.n = t->dims[0];
  d.h = t->dims[1];
  d.w = t->dims[2];
  d.c = t->dims[3];
  return d;
}

static const nn_model_tensor_t *tensor_in(const nn_model_t *m, const nn_model_layer_t *l,
                                          uint32_t k) {
  return &m->tensors[nn_model_layer_input(m, l, k)];
}

static void conv_params(const nn_model_t *m, const nn_model_layer_t *l, nn_conv_params_t *p) {
  p->input_zp = tensor_in(m, l, 0)->zero_point;
  p->output_zp = m->tensors[l->output].zero_point;
  p->stride_h = l->stride_h;
  p->stride_w = l->stride_w;
  p->dilation_h = l->dilation_h;
  p->dilation_w = l->dilation_w;
  p->pad_top = l->pad_top;
  p->pad_left = l->pad_left;
  p->act.min = l->act_min;
  p->act.max = l->act_max;
}

static void add_params(const nn_model_t *m, const nn_model_layer_t *l, nn_add_params_t *p) {
  const int32_t *rq = nn_model_layer_requant(m, l);
  p->input1_zp = tensor_in(m, l, 0)->zero_point;
  p->input2_zp = tensor_in(m, l, 1)->zero_point;
  p->output_zp = m->tensors[l->output].zero_point;
  p->left_shift = l->param0;
  p->input1.multiplier = rq[0];
  p->input2.multiplier = rq[1];
  p->output.multiplier = rq[2];
  p->input1.shift = rq[3];
  p->input2.shift = rq[4];
  p->output.shift = rq[5];
  p->act.min = l->act_min;
  p->act.max = l->act_max;
}

static void requant_params(const nn_model_t *m, const nn_model_layer_t *l, nn_requant_params_t *p) {
  const int32_t *rq = nn_model_layer_requant(m, l);
  p->input_zp = tensor_in(m, l, 0)->zero_point;
  p->output_zp = m->tensors[l->output].zero_point;
  p->quant.multiplier = rq[0];
  p->quant.shift = rq[1];
}

static void pad_params(const nn_model_t *m, const nn_model_layer_t *l, nn_pad_params_t *p) {
  memset(p, 0, sizeof(*p));
  p->before[1] = l->pad_top;
  p->before[2] = l->pad_left;
  p->after[1] = l->pad_bottom;
  p->after[2] = l->pad_right;
  p->pad_value = m->tensors[l->output].zero_point;
}

static int use_1x1(const nn_engine_t *e, const nn_model_layer_t *l) {
  return e->options.kernels == NN_KERNELS_AUTO && l->op == NN_OP_CONV_2D && l->kernel_h == 1 &&
         l->kernel_w == 1 && l->pad_top == 0 && l->pad_left == 0;
}

// A 1x1 stride-1 CONV_2D without padding.
static int pointwise_s1(const nn_model_layer_t *l) {
  return l->op == NN_OP_CONV_2D && l->kernel_h == 1 && l->kernel_w == 1 && l->pad_top == 0 &&
         l->pad_left == 0 && l->stride_h == 1 && l->stride_w == 1;
}

// The ADD `add` reads tensor t as exactly one of its two inputs, and t, the other input and the
// ADD's output are rank-4 tensors of one size (so that their rows line up).
static int add_reads_once(const nn_model_t *m, const nn_model_layer_t *add, uint16_t t) {
  if (add->op != NN_OP_ADD || add->num_inputs != 2) {
    return 0;
  }
  uint16_t a = nn_model_layer_input(m, add, 0), b = nn_model_layer_input(m, add, 1);
  if ((a == t) == (b == t)) {
    return 0;
  }
  const nn_model_tensor_t *o = &m->tensors[t], *ao = &m->tensors[add->output];
  return nn_model_tensor_elems(o) == nn_model_tensor_elems(ao) && o->rank == 4 && ao->rank == 4 &&
         nn_model_tensor_elems(&m->tensors[a == t ? b : a]) == nn_model_tensor_elems(o);
}

// No layer but `reader` reads tensor t.
static int read_only_by(const nn_model_t *m, uint32_t reader, uint16_t t) {
  for (uint32_t lj = 0; lj < m->header->num_layers; ++lj) {
    if (lj == reader) {
      continue;
    }
    for (uint32_t k = 0; k < m->layers[lj].num_inputs; ++k) {
      if (nn_model_layer_input(m, &m->layers[lj], k) == t) {
        return 0;
      }
    }
  }
  return 1;
}

// Layer li is a 1x1 stride-1 CONV_2D read only by the ADD at li + 1 (not a model output), so
// the two can run row chunk by row chunk: the ADD of output rows [a, b) needs only rows [a, b)
// of the convolution and of its other input, which an earlier layer wrote.
static int fusable(const nn_model_t *m, uint32_t li) {
  if (li + 1u >= m->header->num_layers) {
    return 0;
  }
  const nn_model_layer_t *l = &m->layers[li];
  return pointwise_s1(l) && l->output != m->header->box_tensor &&
         l->output != m->header->score_tensor &&
         add_reads_once(m, &m->layers[li + 1u], l->output) && read_only_by(m, li + 1u, l->output);
}

// The one layer that reads the model input, if it is a CONV_2D on [1, H, W, C] with C in
// 2..258 (channel sums of int8 weights fit int16); else -1.
static int32_t gray_layer_of(const nn_model_t *m) {
  const uint16_t input = m->header->input_tensor;
  const nn_model_tensor_t *t = &m->tensors[input];
  int32_t found = -1;
  for (uint32_t li = 0; li < m->header->num_layers; ++li) {
    const nn_model_layer_t *l = &m->layers[li];
    for (uint32_t k = 0; k < l->num_inputs; ++k) {
      if (nn_model_layer_input(m, l, k) == input) {
        if (found >= 0 || l->op != NN_OP_CONV_2D || k != 0) {
          return -1;
        }
        found = (int32_t)li;
      }
    }
  }
  if (found < 0 || t->rank != 4 || t->dims[0] != 1 || t->dims[3] < 2 || t->dims[3] > 258) {
    return -1;
  }
  return found;
}

static size_t gray_weights_size(const nn_model_t *m, int32_t li) {
  if (li < 0) {
    return 0;
  }
  const nn_model_tensor_t *w = &m->tensors[m->layers[li].weights];
  return (size_t)w->dims[0] * (size_t)w->dims[1] * (size_t)w->dims[2] * sizeof(int16_t);
}

int nn_engine_gray_supported(const nn_model_t *model) {
  return model != NULL && model->header != NULL && gray_layer_of(model) >= 0;
}

// QuantizeMultiplier(s * 2^16) of a float32 scale given by its bits, in integers: the 24-bit
// mantissa shifted to Q31 is exact, so no rounding (and no FPU) is involved.
static nn_quant_t scale_q16(uint32_t bits) {
  nn_quant_t q;
  int32_t exp = (int32_t)((bits >> 23) & 0xFFu);
  uint32_t mant = (bits & 0x7FFFFFu) | 0x800000u;
  q.multiplier = (int32_t)(mant << 7);
  q.shift = exp - 127 + 1 + 16;
  if (q.shift > 30 || q.shift < -31) {
    q.multiplier = 0;
    q.shift = 0;
  }
  return q;
}

static void ssd_params(const nn_model_t *m, nn_ssd_params_t *p) {
  const nn_model_ssd_t *s = m->ssd;
  const nn_model_tensor_t *box = &m->tensors[m->header->box_tensor];
  const nn_model_tensor_t *score = &m->tensors[m->header->score_tensor];
  memset(p, 0, sizeof(*p));
  p->num_anchors = (int32_t)s->num_anchors;
  p->num_classes = s->num_classes;
  p->class_offset = s->class_offset;
  p->box_zp = box->zero_point;
  p->box_quant = scale_q16(box->scale_bits);
  p->score_zp = score->zero_point;
  p->score_quant = scale_q16(score->scale_bits);
  p->scores_are_logits = s->scores_are_logits;
  for (uint32_t k = 0; k < 4; ++k) {
    p->scale_q16[k] = s->scale_q16[k];
  }
  p->score_threshold_q16 = s->score_threshold_q16;
  p->iou_threshold_q16 = s->iou_threshold_q16;
  p->max_detections = s->max_detections;
  p->image_h = s->image_h;
  p->image_w = s->image_w;
}

static void anchor_config(const nn_model_t *m, nn_ssd_anchor_config_t *c) {
  const nn_model_ssd_t *s = m->ssd;
  memset(c, 0, sizeof(*c));
  c->num_layers = s->num_layers;
  c->min_scale_q16 = s->min_scale_q16;
  c->max_scale_q16 = s->max_scale_q16;
  c->num_aspect_ratios = s->num_aspects;
  for (uint32_t k = 0; k < NN_MAX_SSD_ASPECTS && k < NN_SSD_MAX_ASPECT_RATIOS; ++k) {
    c->aspect_ratio_q16[k] = s->aspects_q16[k];
  }
  c->interpolated_scale_aspect_ratio_q16 = s->interpolated_q16;
  c->reduce_boxes_in_lowest_layer = s->reduce_lowest;
  c->base_anchor_h_q16 = s->base_anchor_q16[0];
  c->base_anchor_w_q16 = s->base_anchor_q16[1];
  c->image_h = s->image_h;
  c->image_w = s->image_w;
  for (uint32_t k = 0; k < NN_MAX_SSD_LAYERS && k < NN_SSD_MAX_LAYERS; ++k) {
    c->grid_h[k] = s->grid_h[k];
    c->grid_w[k] = s->grid_w[k];
  }
}

static size_t layer_scratch(const nn_model_t *m, uint32_t li) {
  const nn_model_layer_t *l = &m->layers[li];
  if (l->op != NN_OP_CONV_2D && l->op != NN_OP_DEPTHWISE_CONV_2D) {
    return 0;
  }
  nn_dims_t in = dims_of(tensor_in(m, l, 0)), w = dims_of(&m->tensors[l->weights]);
  nn_dims_t out = dims_of(&m->tensors[l->output]);
  size_t a, b = 0;
  if (l->op == NN_OP_DEPTHWISE_CONV_2D) {
    a = nn_depthwise_conv2d_s8_scratch_size(&in, &w, &out);
  } else {
    a = nn_conv2d_s8_scratch_size(&in, &w, &out);
    if (l->kernel_h == 1 && l->kernel_w == 1) {
      b = nn_conv1x1_s8_scratch_size(&in, &w, &out);
    }
  }
  return a > b ? a : b;
}

typedef struct sizes {
  size_t acts, ssd, anchors, kernel_scratch, ssd_scratch, packed, weight_ptrs, gray, total;
} sizes_t;

static void arena_sizes(const nn_model_t *m, const nn_plan_t *plan, sizes_t *s) {
  memset(s, 0, sizeof(*s));
  s->acts = align16(plan->l2_peak_bytes) + align16(plan->l3_peak_bytes);
  s->ssd = align16(sizeof(nn_ssd_t));
  s->anchors =
      m->ssd->anchors_off == 0 ? align16((size_t)m->ssd->num_anchors * sizeof(nn_ssd_anchor_t)) : 0;
  size_t ks = 0;
  for (uint32_t li = 0; li < m->header->num_layers; ++li) {
    size_t v = layer_scratch(m, li);
    ks = v > ks ? v : ks;
  }
  // One kernel scratch per core: tiles are shared by up to NN_CLUSTER_MAX_CORES cores.
  s->kernel_scratch = align16(ks) * NN_CLUSTER_MAX_CORES;
  nn_ssd_params_t p;
  ssd_params(m, &p);
  s->ssd_scratch = align16(nn_ssd_scratch_size(&p));
  size_t scratch = s->kernel_scratch > s->ssd_scratch ? s->kernel_scratch : s->ssd_scratch;
  // The AUTO table re-lays out the most; the reference table nothing.
  const nn_dispatch_t *t = nn_dispatch_select(NN_DISPATCH_AUTO);
  s->packed = t ? align16(nn_dispatch_model_packed_size(t, m)) : 0u;
  s->weight_ptrs = align16((size_t)m->header->num_layers * sizeof(const int8_t *));
  s->gray = align16(gray_weights_size(m, gray_layer_of(m)));
  s->total = s->acts + s->ssd + s->anchors + scratch + s->packed + s->weight_ptrs + s->gray + 16u;
}

size_t nn_engine_arena_size(const nn_model_t *model, const nn_plan_t *plan) {
  if (model == NULL || model->header == NULL || plan == NULL) {
    return 0;
  }
  sizes_t s;
  arena_sizes(model, plan, &s);
  return s.total;
}

static int tensors_overlap(const nn_engine_t *e, uint16_t x, uint16_t y) {
  const nn_plan_tensor_t *px = &e->plan->tensors[x], *py = &e->plan->tensors[y];
  if (px->region == NN_REGION_NONE || px->region != py->region) {
    return 0;
  }
  uint64_t x0 = px->offset, x1 = x0 + nn_model_tensor_bytes(&e->model->tensors[x]);
  uint64_t y0 = py->offset, y1 = y0 + nn_model_tensor_bytes(&e->model->tensors[y]);
  return x0 < y1 && y0 < x1;
}

// The ADD's output is written while later rows of the convolution's input are still to be
// read: the plan may place it over that input (whose life ends at the convolution), and then
// the pair runs layer by layer. Its other tensors are alive together and never overlap.
static int fused_apart(const nn_engine_t *e, uint32_t li) {
  const nn_model_t *m = e->model;
  const nn_model_layer_t *l = &m->layers[li], *add = &m->layers[li + 1u];
  uint16_t out = add->output, conv_in = nn_model_layer_input(m, l, 0);
  uint16_t a = nn_model_layer_input(m, add, 0), b = nn_model_layer_input(m, add, 1);
  return !tensors_overlap(e, out, conv_in) && !tensors_overlap(e, out, a) &&
         !tensors_overlap(e, out, b) && !tensors_overlap(e, l->output, conv_in) &&
         !tensors_overlap(e, a, b);
}

static scout_status_t prepare_layer(const nn_engine_t *e, uint32_t li) {
  const nn_model_t *m = e->model;
  const nn_model_layer_t *l = &m->layers[li];
  const nn_model_tensor_t *out = &m->tensors[l->output];
  nn_dims_t in = dims_of(tensor_in(m, l, 0)), od = dims_of(out);
  switch (l->op) {
    case NN_OP_CONV_2D:
    case NN_OP_DEPTHWISE_CONV_2D: {
      nn_conv_params_t p;
      conv_params(m, l, &p);
      nn_dims_t w = dims_of(&m->tensors[l->weights]);
      if (l->op == NN_OP_DEPTHWISE_CONV_2D) {
        return nn_depthwise_conv2d_s8_prepare(&p, &in, &w, &od);
      }
      if ((int32_t)li == e->gray_layer) {
        in.c = 1;
        w.c = 1;
        return nn_conv_gray_s8_prepare(&p, &in, &w, &od);
      }
      if (use_1x1(e, l)) {
        return nn_conv1x1_s8_prepare(&p, &in, &w, &od);
      }
      return nn_conv2d_s8_prepare(&p, &in, &w, &od);
    }
    case NN_OP_ADD: {
      nn_add_params_t p;
      add_params(m, l, &p);
      return nn_add_s8_prepare(&p);
    }
    case NN_OP_PAD: {
      nn_pad_params_t p;
      pad_params(m, l, &p);
      return nn_pad_s8_prepare(&p, &in, &od);
    }
    case NN_OP_CONCATENATION: {
      nn_dims_t ins[NN_MAX_INPUTS];
      for (uint32_t k = 0; k < l->num_inputs; ++k) {
        ins[k] = dims_of(tensor_in(m, l, k));
      }
      return nn_concat_s8_prepare(l->param0, l->num_inputs, ins, &od);
    }
    case NN_OP_QUANTIZE: {
      nn_requant_params_t p;
      requant_params(m, l, &p);
      return nn_quantize_prepare(&p, 0);
    }
    default:
      return SCOUT_OK;
  }
}

// nn_engine_init's state: the engine being built, the arena's parts and where the next one
// goes, the error message.
typedef struct init_ctx {
  nn_engine_t *e;
  sizes_t s;
  uint8_t *at;
  nn_msg_t mm;
} init_ctx_t;

// Activation regions (L2, L3) and the SSD tables.
static scout_status_t init_regions(init_ctx_t *c) {
  nn_engine_t *e = c->e;
  e->region[NN_REGION_L2] = c->at;
  c->at += align16(e->plan->l2_peak_bytes);
  e->region[NN_REGION_L3] = c->at;
  c->at += align16(e->plan->l3_peak_bytes);
  e->ssd = (nn_ssd_t *)(void *)c->at;
  c->at += c->s.ssd;
  return SCOUT_OK;
}

// The model's own anchors, else generated from its SSD config into the arena.
static scout_status_t init_anchors(init_ctx_t *c) {
  const nn_model_t *model = c->e->model;
  if (model->ssd->anchors_off != 0) {
    c->e->anchors = (const nn_ssd_anchor_t *)(const void *)(model->base + model->ssd->anchors_off);
    return SCOUT_OK;
  }
  nn_ssd_anchor_t *gen = (nn_ssd_anchor_t *)(void *)c->at;
  c->at += c->s.anchors;
  nn_ssd_anchor_config_t cfg;
  anchor_config(model, &cfg);
  int32_t count = 0;
  scout_status_t st = nn_ssd_anchors_generate(&cfg, gen, (int32_t)model->ssd->num_anchors, &count);
  if (st != SCOUT_OK || count != (int32_t)model->ssd->num_anchors) {
    nn_msg_str(&c->mm, "engine: the anchor generator rejects the model's SSD config");
    return st != SCOUT_OK ? st : SCOUT_ERR_ARG;
  }
  c->e->anchors = gen;
  return SCOUT_OK;
}

// Kernel / post-processing scratch and the per-layer weight pointers.
static scout_status_t init_scratch(init_ctx_t *c) {
  nn_engine_t *e = c->e;
  e->scratch = c->at;
  e->scratch_size = c->s.kernel_scratch > c->s.ssd_scratch ? c->s.kernel_scratch : c->s.ssd_scratch;
  c->at += align16(e->scratch_size);
  e->layer_weights = (const int8_t **)(void *)c->at;
  c->at += c->s.weight_ptrs;
  e->gray_layer = -1;
  return SCOUT_OK;
}

// A grayscale input: the one CONV_2D that reads it gets its weights summed over the channels
// (into `at`).
static scout_status_t gray_fold(init_ctx_t *c, uint8_t *at) {
  nn_engine_t *e = c->e;
  int32_t gl = gray_layer_of(e->model);
  if (gl < 0) {
    nn_msg_str(&c->mm,
               "engine: a grayscale input needs a model whose [1, H, W, C] input feeds one "
               "CONV_2D only");
    return SCOUT_ERR_ARG;
  }
  if (e->options.path != NN_PATH_REFERENCE) {
    nn_msg_str(&c->mm, "engine: a grayscale input needs the reference path");
    return SCOUT_ERR_ARG;
  }
  const nn_model_layer_t *l = &e->model->layers[gl];
  nn_dims_t wd = dims_of(&e->model->tensors[l->weights]);
  e->gray_weights = (int16_t *)(void *)at;
  if (nn_conv_gray_fold(&wd, (const int8_t *)nn_model_const_data(e->model, l->weights),
                        e->gray_weights) != SCOUT_OK) {
    nn_msg_str(&c->mm, "engine: the first CONV_2D's weights cannot be summed over its channels");
    return SCOUT_ERR_ARG;
  }
  e->gray_layer = gl;
  return SCOUT_OK;
}

static scout_status_t init_gray(init_ctx_t *c) {
  uint8_t *at = c->at;
  c->at += c->s.gray;
  return c->e->options.gray_input ? gray_fold(c, at) : SCOUT_OK;
}

// The kernel table, and the weights re-laid out once for it (the tiled path keeps the
// originals).
static scout_status_t init_dispatch(init_ctx_t *c) {
  nn_engine_t *e = c->e;
  e->dispatch = nn_dispatch_select(e->options.kernels);
  if (e->dispatch == NULL) {
    nn_msg_str(&c->mm, "engine: unknown kernel selection");
    return SCOUT_ERR_ARG;
  }
  size_t packed = nn_dispatch_model_packed_size(e->dispatch, e->model);
  if (packed > c->s.packed || nn_dispatch_model_pack(e->dispatch, e->model, packed ? c->at : NULL,
                                                     packed, e->layer_weights) != SCOUT_OK) {
    nn_msg_str(&c->mm, "engine: the kernel table refuses to re-lay out the weights");
    return SCOUT_ERR_ARG;
  }
  return SCOUT_OK;
}

// Pairs (1x1 CONV_2D, ADD) that run fused on the reference path.
static scout_status_t init_fusion(init_ctx_t *c) {
  nn_engine_t *e = c->e;
  if (!e->options.fuse || e->options.path != NN_PATH_REFERENCE) {
    return SCOUT_OK;
  }
  for (uint32_t li = 0; li + 1u < e->model->header->num_layers; ++li) {
    if (e->fusion[li] == NN_FUSE_NONE && fusable(e->model, li) && fused_apart(e, li)) {
      e->fusion[li] = NN_FUSE_HEAD;
      e->fusion[li + 1u] = NN_FUSE_TAIL;
    }
  }
  return SCOUT_OK;
}

static scout_status_t init_ssd(init_ctx_t *c) {
  nn_ssd_params_t sp;
  ssd_params(c->e->model, &sp);
  if (nn_ssd_init(c->e->ssd, &sp) != SCOUT_OK) {
    nn_msg_str(&c->mm, "engine: SSD post-processing parameters rejected");
    return SCOUT_ERR_ARG;
  }
  return SCOUT_OK;
}

// Every layer through its kernel's prepare function.
static scout_status_t init_layers(init_ctx_t *c) {
  const nn_model_t *model = c->e->model;
  for (uint32_t li = 0; li < model->header->num_layers; ++li) {
    scout_status_t st = prepare_layer(c->e, li);
    if (st != SCOUT_OK) {
      nn_msg_str(&c->mm, "engine: layer ");
      nn_msg_int(&c->mm, li);
      nn_msg_str(&c->mm, " (");
      nn_msg_str(&c->mm, nn_model_op_name(model->layers[li].op));
      nn_msg_str(&c->mm, ") rejected by its kernel");
      return st;
    }
  }
  return SCOUT_OK;
}

static int init_args_ok(const nn_engine_t *e, const nn_model_t *model, const nn_plan_t *plan,
                        const void *arena) {
  return e != NULL && model != NULL && model->header != NULL && plan != NULL && arena != NULL &&
         ((uintptr_t)arena & 15u) == 0 && plan->num_layers == model->header->num_layers;
}

scout_status_t nn_engine_init(nn_engine_t *e, const nn_model_t *model, const nn_plan_t *plan,
                              const nn_engine_options_t *options, void *arena, size_t arena_size,
                              char *msg, size_t msg_size) {
  init_ctx_t c;
  nn_msg_init(&c.mm, msg, msg_size);
  if (!init_args_ok(e, model, plan, arena)) {
    nn_msg_str(&c.mm, "engine: bad argument (NULL, misaligned arena or a plan of another model)");
    return SCOUT_ERR_ARG;
  }
  arena_sizes(model, plan, &c.s);
  if (arena_size < c.s.total) {
    nn_msg_str(&c.mm, "engine: arena of ");
    nn_msg_int(&c.mm, (int64_t)arena_size);
    nn_msg_str(&c.mm, " bytes, the model needs ");
    nn_msg_int(&c.mm, (int64_t)c.s.total);
    return SCOUT_ERR_NOSPACE;
  }
  memset(e, 0, sizeof(*e));
  e->model = model;
  e->plan = plan;
  e->options = options ? *options : nn_engine_options_default();
  e->arena = (uint8_t *)arena;
  e->arena_size = arena_size;
  c.e = e;
  c.at = e->arena;
  // The arena's parts in order, then the checks that need them.
  static scout_status_t (*const stages[])(init_ctx_t *) = {
      init_regions,  init_anchors, init_scratch, init_gray,
      init_dispatch, init_fusion,  init_ssd,     init_layers,
  };
  for (size_t k = 0; k < sizeof(stages) / sizeof(stages[0]); ++k) {
    scout_status_t st = stages[k](&c);
    if (st != SCOUT_OK) {
      return st;
    }
  }
  return SCOUT_OK;
}

int8_t *nn_engine_tensor(const nn_engine_t *e, uint16_t id) {
  if (e == NULL || id >= e->model->header->num_tensors) {
    return NULL;
  }
  const nn_plan_tensor_t *pt = &e->plan->tensors[id];
  if (pt->region == NN_REGION_NONE) {
    return NULL;
  }
  return (int8_t *)(e->region[pt->region] + pt->offset);
}

int32_t nn_engine_input_channels(const nn_engine_t *e) {
  if (e == NULL) {
    return 0;
  }
  return e->gray_layer >= 0 ? 1 : e->model->tensors[e->model->header->input_tensor].dims[3];
}

int8_t *nn_engine_input(const nn_engine_t *e) {
  return e ? nn_engine_tensor(e, e->model->header->input_tensor) : NULL;
}

void nn_engine_set_callback(nn_engine_t *e, nn_engine_layer_cb_t cb, void *user) {
  e->cb = cb;
  e->cb_user = user;
}

// ---------------------------------------------------------------------------------------------
// Shared by the reference and the tiled paths: a convolution's kernel arguments, the core
// shares, the element-wise ops.

// The kernel arguments of a convolution: a whole layer (conv_args_layer, reference path) or
// one L1 tile of it (conv_args_tile, tiled path).
typedef struct conv_args {
  nn_conv_params_t p;
  nn_per_channel_quant_t q;
  nn_dims_t id, wd, od;
  const int8_t *in;
  const int32_t *bias;
  int8_t *out;
} conv_args_t;

static void conv_args_layer(const nn_engine_t *e, uint32_t li, conv_args_t *a) {
  const nn_model_t *m = e->model;
  const nn_model_layer_t *l = &m->layers[li];
  conv_params(m, l, &a->p);
  const int32_t *rq = nn_model_layer_requant(m, l);
  a->q.multiplier = rq;
  a->q.shift = rq + l->requant_count;
  a->id = dims_of(tensor_in(m, l, 0));
  a->wd = dims_of(&m->tensors[l->weights]);
  a->od = dims_of(&m->tensors[l->output]);
  a->in = nn_engine_tensor(e, nn_model_layer_input(m, l, 0));
  a->bias = (const int32_t *)nn_model_const_data(m, l->bias);
  a->out = nn_engine_tensor(e, l->output);
}

// Layer l's kernel in table t (depthwise, 1x1 or the generic CONV_2D) on weights w.
static scout_status_t conv_call(const nn_dispatch_t *t, const nn_engine_t *e,
                                const nn_model_layer_t *l, const conv_args_t *a, const int8_t *w,
                                const nn_range_t *r, const nn_scratch_t *s) {
  if (l->op == NN_OP_DEPTHWISE_CONV_2D) {
    return t->depthwise(&a->p, &a->q, &a->id, a->in, &a->wd, w, a->bias, &a->od, a->out, r, s);
  }
  if (use_1x1(e, l)) {
    return t->conv1x1(&a->p, &a->q, &a->id, a->in, &a->wd, w, a->bias, &a->od, a->out, r, s);
  }
  return t->conv2d(&a->p, &a->q, &a->id, a->in, &a->wd, w, a->bias, &a->od, a->out, r, s);
}

static void split_range(int32_t n, uint32_t core, uint32_t cores, int32_t *a, int32_t *b) {
  *a = (int32_t)(((int64_t)n * core) / cores);
  *b = (int32_t)(((int64_t)n * (core + 1u)) / cores);
}

// Output channels are shared in groups of this many: the x86 micro-tiles hold 8 or 16
// channels, so a share boundary never cuts a register of outputs in two.
#define SHARE_CH_GROUP 16

// Channels [*a, *b) of `core`'s band of ch channels: groups of SHARE_CH_GROUP split evenly.
static void split_channels(int32_t ch, uint32_t core, uint32_t cores, int32_t *a, int32_t *b) {
  int32_t groups = (ch + SHARE_CH_GROUP - 1) / SHARE_CH_GROUP, g0, g1;
  split_range(groups, core, cores, &g0, &g1);
  *a = g0 * SHARE_CH_GROUP < ch ? g0 * SHARE_CH_GROUP : ch;
  *b = g1 * SHARE_CH_GROUP < ch ? g1 * SHARE_CH_GROUP : ch;
}

// Largest band that `cores` cores get of n rows (channels = 0) or n channels (1).
static int32_t busiest_band(int32_t n, uint32_t cores, int channels) {
  int32_t most = 0;
  for (uint32_t c = 0; c < cores; ++c) {
    int32_t a, b;
    if (channels) {
      split_channels(n, c, cores, &a, &b);
    } else {
      split_range(n, c, cores, &a, &b);
    }
    most = b - a > most ? b - a : most;
  }
  return most;
}

// The tiled path's share of a tile's rows x ch outputs (the cluster's split): a band of rows,
// or of channels where the tile has fewer rows than cores; 0 where the share is empty.
static int tile_share(int32_t rows, int32_t ch, uint32_t core, uint32_t cores, nn_range_t *r) {
  r->row_begin = 0;
  r->row_end = rows;
  r->ch_begin = 0;
  r->ch_end = ch;
  if (rows >= (int32_t)cores) {
    split_range(rows, core, cores, &r->row_begin, &r->row_end);
  } else {
    split_range(ch, core, cores, &r->ch_begin, &r->ch_end);
  }
  return r->row_begin != r->row_end && r->ch_begin != r->ch_end;
}

// This core's share of a convolution output of rows x ch: a band of rows, or a band of
// channel groups where the busiest core gets fewer outputs that way (fewer rows than cores,
// or an odd row count such as 15 on two cores); 0 where the share is empty.
static int conv_share(int32_t rows, int32_t ch, uint32_t core, uint32_t cores, nn_range_t *r) {
  r->row_begin = 0;
  r->row_end = rows;
  r->ch_begin = 0;
  r->ch_end = ch;
  int64_t by_rows = (int64_t)busiest_band(rows, cores, 0) * ch;
  int64_t by_ch = (int64_t)busiest_band(ch, cores, 1) * rows;
  if (by_rows <= by_ch) {
    split_range(rows, core, cores, &r->row_begin, &r->row_end);
  } else {
    split_channels(ch, core, cores, &r->ch_begin, &r->ch_end);
  }
  return r->row_begin != r->row_end && r->ch_begin != r->ch_end;
}

// One core's part of the engine scratch (tiles and slices are shared by the cores).
static nn_scratch_t core_scratch(const nn_engine_t *e, uint32_t core) {
  size_t per_core = e->scratch_size / NN_CLUSTER_MAX_CORES;
  nn_scratch_t s = {per_core ? e->scratch + per_core * core : NULL, per_core};
  return s;
}

// Elements [a, b) of an element-wise layer (ADD, LOGISTIC, else QUANTIZE) from in (and in2,
// ADD) to out; lut is the LOGISTIC table.
static scout_status_t run_elementwise(const nn_engine_t *e, const nn_model_layer_t *l,
                                      const int8_t *in, const int8_t *in2, const int8_t *lut,
                                      int8_t *out, int32_t a, int32_t b) {
  if (a == b) {
    return SCOUT_OK;
  }
  if (l->op == NN_OP_ADD) {
    nn_add_params_t p;
    add_params(e->model, l, &p);
    return e->dispatch->add(&p, in + a, in2 + a, out + a, b - a);
  }
  if (l->op == NN_OP_LOGISTIC) {
    return nn_logistic_s8(lut, in + a, out + a, b - a);
  }
  nn_requant_params_t p;
  requant_params(e->model, l, &p);
  return nn_quantize_s8_s8(&p, in + a, out + a, b - a);
}

// ---------------------------------------------------------------------------------------------
// Reference path: whole tensors, one core.

// A convolution layer (or the output range r of it) through the engine's kernel table, with
// the weights it re-laid out at init where it did. NN_KERNELS_REF runs 1x1 layers on the
// generic CONV_2D kernel too: the specification path.
static scout_status_t dispatch_conv(const nn_engine_t *e, uint32_t li, const conv_args_t *a,
                                    const nn_range_t *r, const nn_scratch_t *s) {
  const nn_model_layer_t *l = &e->model->layers[li];
  if ((int32_t)li == e->gray_layer) {
    const nn_dims_t gid = {a->id.n, a->id.h, a->id.w, 1};
    const nn_dims_t gwd = {a->wd.n, a->wd.h, a->wd.w, 1};
    return e->dispatch->conv_gray(&a->p, &a->q, &gid, a->in, &gwd, e->gray_weights, a->bias, &a->od,
                                  a->out, r);
  }
  const int8_t *w = e->layer_weights[li];
  if (w == NULL) {
    w = (const int8_t *)nn_model_const_data(e->model, l->weights);
  }
  return conv_call(e->dispatch, e, l, a, w, r, s);
}

// Output rows [r0, r1) of the fused pair li (1x1 CONV_2D) and li + 1 (ADD), a chunk of rows
// at a time so that the ADD reads the convolution's rows back from the cache.
static scout_status_t run_fused_rows(const nn_engine_t *e, uint32_t li, int32_t r0, int32_t r1,
                                     const nn_scratch_t *s) {
  const nn_model_t *m = e->model;
  const nn_model_layer_t *add = &m->layers[li + 1u];
  conv_args_t c;
  conv_args_layer(e, li, &c);
  nn_add_params_t ap;
  add_params(m, add, &ap);
  const int8_t *a = nn_engine_tensor(e, nn_model_layer_input(m, add, 0));
  const int8_t *b = nn_engine_tensor(e, nn_model_layer_input(m, add, 1));
  int8_t *out = nn_engine_tensor(e, add->output);
  int32_t row = c.od.w * c.od.c;
  // About 16 KB of convolution output per chunk: it stays in L1/L2 until the ADD reads it.
  int32_t chunk = row > 0 && row < 16384 ? 16384 / row : 1;
  for (int32_t r = r0; r < r1; r += chunk) {
    int32_t re = r + chunk < r1 ? r + chunk : r1;
    nn_range_t cr = {r, re, 0, c.od.c};
    scout_status_t st = dispatch_conv(e, li, &c, &cr, s);
    if (st != SCOUT_OK) {
      return st;
    }
    int32_t e0 = r * row, n = (re - r) * row;
    st = e->dispatch->add(&ap, a + e0, b + e0, out + e0, n);
    if (st != SCOUT_OK) {
      return st;
    }
  }
  return SCOUT_OK;
}

static scout_status_t run_reference(nn_engine_t *e, uint32_t li) {
  const nn_model_t *m = e->model;
  const nn_model_layer_t *l = &m->layers[li];
  const nn_model_tensor_t *out_t = &m->tensors[l->output];
  nn_dims_t od = dims_of(out_t);
  int8_t *out = nn_engine_tensor(e, l->output);
  const int8_t *in = nn_engine_tensor(e, nn_model_layer_input(m, l, 0));
  nn_dims_t id = dims_of(tensor_in(m, l, 0));
  int32_t count = (int32_t)nn_model_tensor_elems(out_t);
  nn_scratch_t scratch = {e->scratch, e->scratch_size};
  if (e->fusion[li] == NN_FUSE_HEAD) {
    return run_fused_rows(e, li, 0, od.h, &scratch);
  }
  switch (l->op) {
    case NN_OP_CONV_2D:
    case NN_OP_DEPTHWISE_CONV_2D: {
      conv_args_t a;
      conv_args_layer(e, li, &a);
      nn_range_t all = nn_range_all(&a.od);
      return dispatch_conv(e, li, &a, &all, &scratch);
    }
    case NN_OP_ADD: {
      nn_add_params_t p;
      add_params(m, l, &p);
      return e->dispatch->add(&p, in, nn_engine_tensor(e, nn_model_layer_input(m, l, 1)), out,
                              count);
    }
    case NN_OP_PAD: {
      nn_pad_params_t p;
      pad_params(m, l, &p);
      return nn_pad_s8(&p, &id, in, &od, out);
    }
    case NN_OP_RESHAPE:
      memmove(out, in, (size_t)count);
      return SCOUT_OK;
    case NN_OP_CONCATENATION: {
      nn_dims_t dims[NN_MAX_INPUTS];
      const int8_t *ins[NN_MAX_INPUTS];
      for (uint32_t k = 0; k < l->num_inputs; ++k) {
        dims[k] = dims_of(tensor_in(m, l, k));
        ins[k] = nn_engine_tensor(e, nn_model_layer_input(m, l, k));
      }
      return nn_concat_s8(l->param0, l->num_inputs, dims, ins, NULL, &od, out);
    }
    case NN_OP_LOGISTIC:
      return nn_logistic_s8((const int8_t *)(const void *)(m->base + l->param0), in, out, count);
    case NN_OP_QUANTIZE: {
      nn_requant_params_t p;
      requant_params(m, l, &p);
      return nn_quantize_s8_s8(&p, in, out, count);
    }
    default:
      return SCOUT_ERR_UNSUPPORTED;
  }
}

// Reference path on the open cluster: whole tensors in L2, each core one slice of the output
// rows (or channels, or elements). RESHAPE and CONCATENATION stay on core 0.

typedef struct par_job {
  nn_engine_t *e;
  uint32_t li;
  scout_status_t status[NN_CLUSTER_MAX_CORES];
} par_job_t;

static scout_status_t par_fused(nn_engine_t *e, uint32_t li, uint32_t core, uint32_t cores) {
  int32_t a, b;
  split_range(e->model->tensors[e->model->layers[li].output].dims[1], core, cores, &a, &b);
  nn_scratch_t s = core_scratch(e, core);
  return a == b ? SCOUT_OK : run_fused_rows(e, li, a, b, &s);
}

static scout_status_t par_conv(nn_engine_t *e, uint32_t li, uint32_t core, uint32_t cores) {
  conv_args_t a;
  conv_args_layer(e, li, &a);
  nn_range_t r;
  if (!conv_share(a.od.h, a.od.c, core, cores, &r)) {
    return SCOUT_OK;
  }
  nn_scratch_t s = core_scratch(e, core);
  return dispatch_conv(e, li, &a, &r, &s);
}

static scout_status_t par_pad(nn_engine_t *e, uint32_t li, uint32_t core, uint32_t cores) {
  const nn_model_t *m = e->model;
  const nn_model_layer_t *l = &m->layers[li];
  nn_dims_t id = dims_of(tensor_in(m, l, 0)), od = dims_of(&m->tensors[l->output]);
  nn_pad_params_t p;
  pad_params(m, l, &p);
  int32_t a, b;
  split_range(od.h, core, cores, &a, &b);
  nn_range_t r = {a, b, 0, od.c};
  return a == b ? SCOUT_OK
                : nn_pad_s8_range(&p, &id, nn_engine_tensor(e, nn_model_layer_input(m, l, 0)), &od,
                                  nn_engine_tensor(e, l->output), &r);
}

static scout_status_t par_elementwise(nn_engine_t *e, uint32_t li, uint32_t core, uint32_t cores) {
  const nn_model_t *m = e->model;
  const nn_model_layer_t *l = &m->layers[li];
  int32_t a, b;
  split_range((int32_t)nn_model_tensor_elems(&m->tensors[l->output]), core, cores, &a, &b);
  const int8_t *in2 =
      l->op == NN_OP_ADD ? nn_engine_tensor(e, nn_model_layer_input(m, l, 1)) : NULL;
  const int8_t *lut =
      l->op == NN_OP_LOGISTIC ? (const int8_t *)(const void *)(m->base + l->param0) : NULL;
  return run_elementwise(e, l, nn_engine_tensor(e, nn_model_layer_input(m, l, 0)), in2, lut,
                         nn_engine_tensor(e, l->output), a, b);
}

static scout_status_t par_slice(nn_engine_t *e, uint32_t li, uint32_t core, uint32_t cores) {
  if (e->fusion[li] == NN_FUSE_HEAD) {
    return par_fused(e, li, core, cores);
  }
  switch (e->model->layers[li].op) {
    case NN_OP_CONV_2D:
    case NN_OP_DEPTHWISE_CONV_2D:
      return par_conv(e, li, core, cores);
    case NN_OP_PAD:
      return par_pad(e, li, core, cores);
    case NN_OP_ADD:
    case NN_OP_LOGISTIC:
    case NN_OP_QUANTIZE:
      return par_elementwise(e, li, core, cores);
    default:
      return core == 0 ? run_reference(e, li) : SCOUT_OK;
  }
}

static void par_worker(void *arg) {
  par_job_t *j = (par_job_t *)arg;
  uint32_t core = nn_cluster_core_id();
  j->status[core] = par_slice(j->e, j->li, core, nn_cluster_cores());
}

// 1 when layer li is worth sharing: an op the cores can split, with at least
// options.parallel_min_work multiply-accumulates plus output bytes (a fork and join costs
// about a microsecond on the host; a small layer runs faster on core 0 alone).
static int worth_sharing(const nn_engine_t *e, uint32_t li) {
  const nn_model_t *m = e->model;
  const nn_model_layer_t *l = &m->layers[li];
  switch (l->op) {
    case NN_OP_CONV_2D:
    case NN_OP_DEPTHWISE_CONV_2D:
    case NN_OP_PAD:
    case NN_OP_ADD:
    case NN_OP_LOGISTIC:
    case NN_OP_QUANTIZE:
      break;
    default:
      return 0;  // RESHAPE, CONCATENATION: core 0
  }
  uint64_t work = nn_model_tensor_elems(&m->tensors[l->output]);
  if (l->op == NN_OP_CONV_2D || l->op == NN_OP_DEPTHWISE_CONV_2D) {
    work += nn_model_layer_macs(m, l);
  }
  if (e->fusion[li] == NN_FUSE_HEAD) {
    work += nn_model_tensor_elems(&m->tensors[m->layers[li + 1u].output]);
  }
  return work >= e->options.parallel_min_work;
}

static scout_status_t run_parallel(nn_engine_t *e, uint32_t li) {
  if (!worth_sharing(e, li)) {
    return run_reference(e, li);
  }
  static par_job_t job;  // one layer at a time
  memset(&job, 0, sizeof(job));
  job.e = e;
  job.li = li;
  nn_cluster_fork(par_worker, &job);
  for (uint32_t c = 0; c < nn_cluster_cores(); ++c) {
    if (job.status[c] != SCOUT_OK) {
      return job.status[c];
    }
  }
  return SCOUT_OK;
}

// ---------------------------------------------------------------------------------------------
// Tiled path: the planned L1 tiles, DMA in/out with double buffers, the cores of the cluster
// sharing every tile. Core 0 drives the DMA; barriers separate the phases.

typedef struct tile {
  int32_t r0, r1;  ///< output rows (conv, depthwise, PAD)
  int32_t c0, c1;  ///< output channels (conv, depthwise)
  int32_t e0, e1;  ///< elements (element-wise ops)
  int32_t i0, i1;  ///< input rows of the band
} tile_t;

typedef struct job {
  nn_engine_t *e;
  uint32_t li;
  nn_tile_layout_t lay;
  uint8_t *l1;
  uint32_t ntiles;
  nn_dma_cmd_t in_cmd[2], in2_cmd[2], out_cmd[2];
  int32_t loaded_chunk;  ///< channel chunk whose weights are in L1 (-1 none)
  scout_status_t status[NN_CLUSTER_MAX_CORES];
} job_t;

static void tile_of(const job_t *j, uint32_t t, tile_t *o) {
  const nn_model_t *m = j->e->model;
  const nn_model_layer_t *l = &m->layers[j->li];
  const nn_plan_layer_t *pl = &j->e->plan->layers[j->li];
  const nn_model_tensor_t *out = &m->tensors[l->output];
  const nn_model_tensor_t *in = tensor_in(m, l, 0);
  memset(o, 0, sizeof(*o));
  if (l->op == NN_OP_CONV_2D || l->op == NN_OP_DEPTHWISE_CONV_2D || l->op == NN_OP_PAD) {
    uint32_t rows = pl->tile_rows;
    uint32_t row_tiles = ((uint32_t)out->dims[1] + rows - 1u) / rows;
    uint32_t ct = t / row_tiles, rt = t % row_tiles;
    o->r0 = (int32_t)(rt * rows);
    o->r1 = o->r0 + (int32_t)rows;
    if (o->r1 > out->dims[1]) {
      o->r1 = out->dims[1];
    }
    o->c0 = (int32_t)(ct * pl->tile_ch);
    o->c1 = o->c0 + (int32_t)pl->tile_ch;
    if (o->c1 > out->dims[3]) {
      o->c1 = out->dims[3];
    }
    if (l->op == NN_OP_PAD) {
      o->i0 = o->r0 - l->pad_top;
      o->i1 = o->r1 - l->pad_top;
      o->i0 = o->i0 < 0 ? 0 : (o->i0 > in->dims[1] ? in->dims[1] : o->i0);
      o->i1 = o->i1 < 0 ? 0 : (o->i1 > in->dims[1] ? in->dims[1] : o->i1);
    } else {
      nn_plan_conv_rows(l, in->dims[1], o->r0, o->r1, &o->i0, &o->i1);
    }
  } else {
    uint32_t n = nn_model_tensor_elems(out);
    o->e0 = (int32_t)(t * pl->tile_elems);
    o->e1 = o->e0 + (int32_t)pl->tile_elems;
    if ((uint32_t)o->e1 > n) {
      o->e1 = (int32_t)n;
    }
  }
}

// Starts the input DMA of tile t into buffer b (core 0).
static void load_inputs(job_t *j, uint32_t t, uint32_t b) {
  const nn_model_t *m = j->e->model;
  const nn_model_layer_t *l = &m->layers[j->li];
  const nn_model_tensor_t *in = tensor_in(m, l, 0);
  int8_t *src = nn_engine_tensor(j->e, nn_model_layer_input(m, l, 0));
  tile_t tl;
  tile_of(j, t, &tl);
  uint32_t wc = (uint32_t)in->dims[2] * (uint32_t)in->dims[3];
  switch (l->op) {
    case NN_OP_CONV_2D:
      nn_cluster_dma(src + (size_t)tl.i0 * wc, j->l1 + j->lay.in[b], (uint32_t)(tl.i1 - tl.i0) * wc,
                     1, 0, 1, &j->in_cmd[b]);
      break;
    case NN_OP_DEPTHWISE_CONV_2D:
    case NN_OP_PAD:
      nn_cluster_dma(src + (size_t)tl.i0 * wc + (size_t)tl.c0, j->l1 + j->lay.in[b],
                     (uint32_t)(tl.c1 - tl.c0), (uint32_t)(tl.i1 - tl.i0) * (uint32_t)in->dims[2],
                     (uint32_t)in->dims[3], 1, &j->in_cmd[b]);
      break;
    case NN_OP_ADD:
      nn_cluster_dma(nn_engine_tensor(j->e, nn_model_layer_input(m, l, 1)) + tl.e0,
                     j->l1 + j->lay.in2[b], (uint32_t)(tl.e1 - tl.e0), 1, 0, 1, &j->in2_cmd[b]);
      nn_cluster_dma(src + tl.e0, j->l1 + j->lay.in[b], (uint32_t)(tl.e1 - tl.e0), 1, 0, 1,
                     &j->in_cmd[b]);
      break;
    default:
      nn_cluster_dma(src + tl.e0, j->l1 + j->lay.in[b], (uint32_t)(tl.e1 - tl.e0), 1, 0, 1,
                     &j->in_cmd[b]);
      break;
  }
}

static void wait_inputs(job_t *j, uint32_t b) {
  nn_cluster_dma_wait(&j->in_cmd[b]);
  if (j->e->model->layers[j->li].op == NN_OP_ADD) {
    nn_cluster_dma_wait(&j->in2_cmd[b]);
  }
}

// Weights, bias and requantization of the channel chunk of tile t (core 0, synchronous).
static void load_weights(job_t *j, uint32_t t) {
  const nn_model_t *m = j->e->model;
  const nn_model_layer_t *l = &m->layers[j->li];
  tile_t tl;
  tile_of(j, t, &tl);
  if (l->op != NN_OP_CONV_2D && l->op != NN_OP_DEPTHWISE_CONV_2D) {
    if (l->op == NN_OP_LOGISTIC && j->loaded_chunk < 0) {
      nn_dma_cmd_t cmd;
      nn_cluster_dma((void *)(uintptr_t)(m->base + l->param0), j->l1 + j->lay.lut, 256, 1, 0, 1,
                     &cmd);
      nn_cluster_dma_wait(&cmd);
      j->loaded_chunk = 0;
    }
    return;
  }
  if (j->loaded_chunk == tl.c0) {
    return;
  }
  const nn_model_tensor_t *wt = &m->tensors[l->weights];
  uint8_t *w = (uint8_t *)(uintptr_t)nn_model_const_data(m, l->weights);
  uint32_t n = (uint32_t)(tl.c1 - tl.c0);
  uint32_t cap = j->e->plan->layers[j->li].tile_ch;
  nn_dma_cmd_t cmd[4];
  if (l->op == NN_OP_DEPTHWISE_CONV_2D) {
    nn_cluster_dma(w + tl.c0, j->l1 + j->lay.weights, n, (uint32_t)(wt->dims[1] * wt->dims[2]),
                   (uint32_t)wt->dims[3], 1, &cmd[0]);
  } else {
    uint32_t per = (uint32_t)(wt->dims[1] * wt->dims[2] * wt->dims[3]);
    nn_cluster_dma(w + (size_t)tl.c0 * per, j->l1 + j->lay.weights, n * per, 1, 0, 1, &cmd[0]);
  }
  const int32_t *rq = nn_model_layer_requant(m, l);
  nn_cluster_dma((void *)(uintptr_t)(rq + tl.c0), j->l1 + j->lay.quant, n * 4u, 1, 0, 1, &cmd[1]);
  nn_cluster_dma((void *)(uintptr_t)(rq + l->requant_count + tl.c0),
                 j->l1 + j->lay.quant + cap * 4u, n * 4u, 1, 0, 1, &cmd[2]);
  uint32_t ncmd = 3;
  if (l->bias != NN_NO_TENSOR) {
    const int32_t *b = (const int32_t *)nn_model_const_data(m, l->bias);
    nn_cluster_dma((void *)(uintptr_t)(b + tl.c0), j->l1 + j->lay.bias, n * 4u, 1, 0, 1, &cmd[3]);
    ncmd = 4;
  }
  for (uint32_t k = 0; k < ncmd; ++k) {
    nn_cluster_dma_wait(&cmd[k]);
  }
  j->loaded_chunk = tl.c0;
}

static void store_output(job_t *j, uint32_t t, uint32_t b) {
  const nn_model_t *m = j->e->model;
  const nn_model_layer_t *l = &m->layers[j->li];
  const nn_model_tensor_t *out = &m->tensors[l->output];
  int8_t *dst = nn_engine_tensor(j->e, l->output);
  tile_t tl;
  tile_of(j, t, &tl);
  uint32_t wc = (uint32_t)out->dims[2] * (uint32_t)out->dims[3];
  if (l->op == NN_OP_CONV_2D || l->op == NN_OP_DEPTHWISE_CONV_2D || l->op == NN_OP_PAD) {
    nn_cluster_dma(dst + (size_t)tl.r0 * wc + (size_t)tl.c0, j->l1 + j->lay.out[b],
                   (uint32_t)(tl.c1 - tl.c0), (uint32_t)(tl.r1 - tl.r0) * (uint32_t)out->dims[2],
                   (uint32_t)out->dims[3], 0, &j->out_cmd[b]);
  } else {
    nn_cluster_dma(dst + tl.e0, j->l1 + j->lay.out[b], (uint32_t)(tl.e1 - tl.e0), 1, 0, 0,
                   &j->out_cmd[b]);
  }
}

// The layer's arguments restricted to tile tl, from and to L1 buffer b: its input band, its
// channel chunk, the chunk's weights, bias and requantization in L1.
static void conv_args_tile(const job_t *j, const tile_t *tl, uint32_t b, conv_args_t *a) {
  const nn_engine_t *e = j->e;
  const nn_model_layer_t *l = &e->model->layers[j->li];
  const int depthwise = l->op == NN_OP_DEPTHWISE_CONV_2D;
  const int32_t nch = tl->c1 - tl->c0, nrows = tl->r1 - tl->r0;
  conv_args_layer(e, j->li, a);
  a->p.pad_top = l->pad_top + tl->i0 - tl->r0 * l->stride_h;
  const int32_t in_c = a->id.c;
  a->id.n = 1;
  a->id.h = tl->i1 - tl->i0;
  a->id.c = depthwise ? nch : in_c;
  a->wd.n = depthwise ? 1 : nch;
  a->wd.h = l->kernel_h;
  a->wd.w = l->kernel_w;
  a->wd.c = depthwise ? nch : in_c;
  a->od.n = 1;
  a->od.h = nrows;
  a->od.c = nch;
  uint32_t cap = e->plan->layers[j->li].tile_ch;
  const int32_t *q = (const int32_t *)(const void *)(j->l1 + j->lay.quant);
  a->q.multiplier = q;
  a->q.shift = q + cap;
  a->bias = l->bias != NN_NO_TENSOR ? (const int32_t *)(const void *)(j->l1 + j->lay.bias) : NULL;
  a->in = (const int8_t *)(j->l1 + j->lay.in[b]);
  a->out = (int8_t *)(j->l1 + j->lay.out[b]);
}

static scout_status_t tile_conv(const job_t *j, const tile_t *tl, uint32_t b, uint32_t core,
                                uint32_t cores) {
  conv_args_t a;
  conv_args_tile(j, tl, b, &a);
  nn_range_t r;
  if (!tile_share(a.od.h, a.od.c, core, cores, &r)) {
    return SCOUT_OK;
  }
  nn_scratch_t s = core_scratch(j->e, core);
  // The reference table: the tile's weights are the model's own layout (see nn_engine.h).
  return conv_call(nn_dispatch_ref(), j->e, &j->e->model->layers[j->li], &a,
                   (const int8_t *)(j->l1 + j->lay.weights), &r, &s);
}

static scout_status_t tile_pad(const job_t *j, const tile_t *tl, uint32_t b, uint32_t core,
                               uint32_t cores) {
  const nn_model_t *m = j->e->model;
  const nn_model_layer_t *l = &m->layers[j->li];
  const nn_model_tensor_t *in_t = tensor_in(m, l, 0), *out_t = &m->tensors[l->output];
  const int8_t *in = (const int8_t *)(j->l1 + j->lay.in[b]);
  int8_t *out = (int8_t *)(j->l1 + j->lay.out[b]);
  int32_t nrows = tl->r1 - tl->r0, nch = tl->c1 - tl->c0;
  int32_t a, bb;
  split_range(nrows, core, cores, &a, &bb);
  if (a == bb) {
    return SCOUT_OK;
  }
  uint32_t wc = (uint32_t)out_t->dims[2] * (uint32_t)nch;
  if (tl->i1 <= tl->i0) {
    // A tile of padding rows only.
    memset(out + (size_t)a * wc, (int)(uint8_t)out_t->zero_point, (size_t)(bb - a) * wc);
    return SCOUT_OK;
  }
  nn_pad_params_t p;
  pad_params(m, l, &p);
  p.before[1] = tl->i0 + l->pad_top - tl->r0;
  p.after[1] = tl->r1 - (tl->i1 + l->pad_top);
  nn_dims_t id = {1, tl->i1 - tl->i0, in_t->dims[2], nch};
  nn_dims_t od = {1, nrows, out_t->dims[2], nch};
  nn_range_t r = {a, bb, 0, nch};
  return nn_pad_s8_range(&p, &id, in, &od, out, &r);
}

static scout_status_t tile_elementwise(const job_t *j, const tile_t *tl, uint32_t b, uint32_t core,
                                       uint32_t cores) {
  int32_t a, bb;
  split_range(tl->e1 - tl->e0, core, cores, &a, &bb);
  return run_elementwise(j->e, &j->e->model->layers[j->li], (const int8_t *)(j->l1 + j->lay.in[b]),
                         (const int8_t *)(j->l1 + j->lay.in2[b]),
                         (const int8_t *)(j->l1 + j->lay.lut), (int8_t *)(j->l1 + j->lay.out[b]), a,
                         bb);
}

// This core's share of tile t, from and to L1 buffer b.
static scout_status_t compute_tile(job_t *j, uint32_t t, uint32_t b, uint32_t core,
                                   uint32_t cores) {
  tile_t tl;
  tile_of(j, t, &tl);
  switch (j->e->model->layers[j->li].op) {
    case NN_OP_CONV_2D:
    case NN_OP_DEPTHWISE_CONV_2D:
      return tile_conv(j, &tl, b, core, cores);
    case NN_OP_PAD:
      return tile_pad(j, &tl, b, core, cores);
    default:
      return tile_elementwise(j, &tl, b, core, cores);
  }
}

static void tiled_worker(void *arg) {
  job_t *j = (job_t *)arg;
  uint32_t core = nn_cluster_core_id(), cores = nn_cluster_cores();
  scout_status_t st = SCOUT_OK;
  if (core == 0) {
    load_weights(j, 0);
    load_inputs(j, 0, 0);
    wait_inputs(j, 0);
  }
  nn_cluster_barrier();
  for (uint32_t t = 0; t < j->ntiles; ++t) {
    uint32_t b = t & 1u;
    if (core == 0 && t + 1u < j->ntiles) {
      load_inputs(j, t + 1u, b ^ 1u);  // prefetch while the team computes tile t
    }
    scout_status_t s = compute_tile(j, t, b, core, cores);
    if (s != SCOUT_OK && st == SCOUT_OK) {
      st = s;
    }
    nn_cluster_barrier();
    if (core == 0) {
      if (t >= 1u) {
        nn_cluster_dma_wait(&j->out_cmd[b ^ 1u]);
      }
      store_output(j, t, b);
      if (t + 1u < j->ntiles) {
        wait_inputs(j, b ^ 1u);
        load_weights(j, t + 1u);
      }
    }
    nn_cluster_barrier();
  }
  if (core == 0 && j->ntiles > 0) {
    nn_cluster_dma_wait(&j->out_cmd[(j->ntiles - 1u) & 1u]);
  }
  j->status[core] = st;
}

static scout_status_t run_tiled(nn_engine_t *e, uint32_t li) {
  const nn_plan_layer_t *pl = &e->plan->layers[li];
  if (pl->tiles == 0) {
    return run_reference(e, li);  // RESHAPE / CONCATENATION: L2 copies
  }
  size_t l1_size = 0;
  uint8_t *l1 = nn_cluster_l1(&l1_size);
  uint32_t cores = nn_cluster_cores();
  if (l1 == NULL || cores == 0 || pl->l1_bytes > l1_size) {
    return SCOUT_ERR_STATE;
  }
  static job_t job;  // one layer at a time; static keeps it off the small cluster stacks
  memset(&job, 0, sizeof(job));
  job.e = e;
  job.li = li;
  job.l1 = l1;
  job.ntiles = pl->tiles;
  job.loaded_chunk = -1;
  nn_tile_layout(e->model, li, pl->tile_rows, pl->tile_ch, pl->tile_elems, &job.lay);
  nn_cluster_fork(tiled_worker, &job);
  for (uint32_t c = 0; c < cores; ++c) {
    if (job.status[c] != SCOUT_OK) {
      return job.status[c];
    }
  }
  return SCOUT_OK;
}

int nn_engine_layer_fusion(const nn_engine_t *e, uint32_t li) {
  if (e == NULL || e->model == NULL || li >= e->model->header->num_layers) {
    return NN_FUSE_NONE;
  }
  return e->fusion[li];
}

scout_status_t nn_engine_run_layer(nn_engine_t *e, uint32_t li) {
  if (e == NULL || li >= e->model->header->num_layers) {
    return SCOUT_ERR_ARG;
  }
  scout_status_t st;
  if (e->fusion[li] == NN_FUSE_TAIL) {
    st = SCOUT_OK;  // the layer before computed it
  } else if (e->options.path == NN_PATH_TILED) {
    st = run_tiled(e, li);
  } else if (nn_cluster_cores() > 1) {
    st = run_parallel(e, li);
  } else {
    st = run_reference(e, li);
  }
  if (st == SCOUT_OK && e->cb != NULL) {
    const nn_model_layer_t *l = &e->model->layers[li];
    e->cb(e->cb_user, li, nn_engine_tensor(e, l->output),
          nn_model_tensor_bytes(&e->model->tensors[l->output]));
  }
  return st;
}

scout_status_t nn_engine_run(nn_engine_t *e) {
  if (e == NULL || e->model == NULL) {
    return SCOUT_ERR_ARG;
  }
  for (uint32_t li = 0; li < e->model->header->num_layers; ++li) {
    scout_status_t st = nn_engine_run_layer(e, li);
    if (st != SCOUT_OK) {
      return st;
    }
  }
  return SCOUT_OK;
}

scout_status_t nn_engine_detect(nn_engine_t *e, nn_ssd_detection_t *detections, int32_t capacity,
                                int32_t *count) {
  if (e == NULL || detections == NULL || count == NULL) {
    return SCOUT_ERR_ARG;
  }
  const nn_model_header_t *h = e->model->header;
  nn_scratch_t s = {e->scratch, e->scratch_size};
  return nn_ssd_detect(e->ssd, e->anchors, nn_engine_tensor(e, h->box_tensor),
                       nn_engine_tensor(e, h->score_tensor), detections, capacity, count, &s);
}
