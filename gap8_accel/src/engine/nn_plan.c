#include "nn/nn_plan.h"

#include <string.h>

#include "nn_msg.h"
#include "nn_tile.h"

static uint32_t align_up(uint32_t v) {
  return (v + NN_PLAN_ALIGN - 1u) & ~(NN_PLAN_ALIGN - 1u);
}

void nn_plan_conv_rows(const nn_model_layer_t *layer, int32_t in_h, int32_t r0, int32_t r1,
                       int32_t *i0, int32_t *i1) {
  int32_t a = r0 * layer->stride_h - layer->pad_top;
  int32_t b = (r1 - 1) * layer->stride_h - layer->pad_top + layer->kernel_h;
  *i0 = a < 0 ? 0 : a;
  *i1 = b > in_h ? in_h : b;
}

void nn_tile_layout(const nn_model_t *model, uint32_t li, uint32_t rows, uint32_t ch,
                    uint32_t elems, nn_tile_layout_t *o) {
  const nn_model_layer_t *l = &model->layers[li];
  const nn_model_tensor_t *in = &model->tensors[nn_model_layer_input(model, l, 0)];
  const nn_model_tensor_t *out = &model->tensors[l->output];
  memset(o, 0, sizeof(*o));
  uint32_t in_b = 0, out_b = 0, w_b = 0, b_b = 0, q_b = 0, lut_b = 0, in2_b = 0;
  switch (l->op) {
    case NN_OP_CONV_2D:
    case NN_OP_DEPTHWISE_CONV_2D: {
      int32_t depthwise = l->op == NN_OP_DEPTHWISE_CONV_2D;
      // The largest band any tile of `rows` rows needs (interior tiles need the most).
      uint32_t band = (rows - 1u) * l->stride_h + l->kernel_h;
      if (band > (uint32_t)in->dims[1]) {
        band = (uint32_t)in->dims[1];
      }
      uint32_t cin = depthwise ? ch : (uint32_t)in->dims[3];
      in_b = band * (uint32_t)in->dims[2] * cin;
      out_b = rows * (uint32_t)out->dims[2] * ch;
      w_b = ch * l->kernel_h * l->kernel_w * (depthwise ? 1u : (uint32_t)in->dims[3]);
      b_b = l->bias != NN_NO_TENSOR ? ch * 4u : 0u;
      q_b = ch * 8u;
      break;
    }
    case NN_OP_PAD:
      // Rows x channel chunks, as a depthwise tile (a band never has more rows than the tile).
      in_b = rows * (uint32_t)in->dims[2] * ch;
      out_b = rows * (uint32_t)out->dims[2] * ch;
      break;
    case NN_OP_ADD:
      in_b = elems;
      in2_b = elems;
      out_b = elems;
      break;
    case NN_OP_LOGISTIC:
      in_b = elems;
      out_b = elems;
      lut_b = 256;
      break;
    case NN_OP_QUANTIZE:
      in_b = elems;
      out_b = elems;
      break;
    default:
      return;
  }
  uint32_t at = 0;
  for (uint32_t k = 0; k < 2; ++k) {
    o->in[k] = at;
    at += align_up(in_b);
  }
  for (uint32_t k = 0; k < 2; ++k) {
    o->in2[k] = at;
    at += align_up(in2_b);
  }
  for (uint32_t k = 0; k < 2; ++k) {
    o->out[k] = at;
    at += align_up(out_b);
  }
  o->weights = at;
  at += align_up(w_b);
  o->bias = at;
  at += align_up(b_b);
  o->quant = at;
  at += align_up(q_b);
  o->lut = at;
  at += align_up(lut_b);
  o->in_bytes = in_b;
  o->out_bytes = out_b;
  o->total = at;
}

static uint32_t ceil_div(uint32_t a, uint32_t b) {
  return (a + b - 1u) / b;
}

// Fewest tiles (rows x channel chunks) whose layout fits the L1 budget; 0 when none fits.
// Convolutions, depthwise convolutions and PAD.
static uint32_t plan_conv(const nn_model_t *model, uint32_t li, uint32_t budget,
                          nn_plan_layer_t *pl) {
  const nn_model_layer_t *l = &model->layers[li];
  const nn_model_tensor_t *out = &model->tensors[l->output];
  uint32_t h = (uint32_t)out->dims[1], cout = (uint32_t)out->dims[3];
  uint32_t best = 0, prev_chunk = 0;
  nn_tile_layout_t lay;
  for (uint32_t split = 1; split <= cout; ++split) {
    uint32_t chunk = ceil_div(cout, split);
    if (chunk == prev_chunk) {
      continue;
    }
    prev_chunk = chunk;
    uint32_t ch_tiles = ceil_div(cout, chunk);
    if (best != 0 && ch_tiles >= best) {
      break;
    }
    // Largest row count that fits (layout size grows with rows).
    uint32_t lo = 0, hi = h;
    while (lo < hi) {
      uint32_t mid = (lo + hi + 1u) / 2u;
      nn_tile_layout(model, li, mid, chunk, 0, &lay);
      if (lay.total <= budget) {
        lo = mid;
      } else {
        hi = mid - 1u;
      }
    }
    if (lo == 0) {
      continue;
    }
    // Even out the rows over the tiles the count needs (same tiles, smaller buffers).
    uint32_t row_tiles = ceil_div(h, lo);
    uint32_t rows = ceil_div(h, row_tiles);
    uint32_t tiles = row_tiles * ch_tiles;
    if (best == 0 || tiles < best) {
      best = tiles;
      nn_tile_layout(model, li, rows, chunk, 0, &lay);
      pl->tiles = tiles;
      pl->tile_rows = rows;
      pl->tile_ch = chunk;
      pl->l1_bytes = lay.total;
    }
  }
  return best;
}

static uint32_t plan_elems(const nn_model_t *model, uint32_t li, uint32_t budget,
                           nn_plan_layer_t *pl) {
  const nn_model_tensor_t *out = &model->tensors[model->layers[li].output];
  uint32_t n = nn_model_tensor_elems(out);
  nn_tile_layout_t lay;
  // Layout size is linear in the element count: size(e) = per * e + fixed, with padding slack.
  nn_tile_layout(model, li, 0, 0, 0, &lay);
  uint32_t fixed = lay.total;
  nn_tile_layout(model, li, 0, 0, 16, &lay);
  uint32_t per16 = lay.total - fixed;
  if (fixed >= budget || per16 == 0) {
    return 0;
  }
  uint32_t e = ((budget - fixed) / per16) * 16u;
  if (e == 0) {
    return 0;
  }
  if (e > n) {
    e = n;
  }
  uint32_t tiles = ceil_div(n, e);
  e = align_up(ceil_div(n, tiles));
  if (e > n) {
    e = n;
  }
  nn_tile_layout(model, li, 0, 0, e, &lay);
  pl->tiles = tiles;
  pl->tile_elems = e;
  pl->l1_bytes = lay.total;
  return tiles;
}

typedef struct life {
  int32_t first, last;
  uint32_t bytes;
} life_t;

static int overlap_time(const life_t *a, const life_t *b) {
  return a->first <= b->last && b->first <= a->last;
}

// Lowest offset in `region` where tensor t fits beside the already placed tensors it lives with.
static uint32_t place(const nn_plan_t *plan, const life_t *life, const uint16_t *placed,
                      uint32_t np, uint32_t t, uint8_t region) {
  uint32_t best = 0xFFFFFFFFu;
  for (uint32_t k = 0; k <= np; ++k) {
    uint32_t cand = 0;
    if (k < np) {
      uint32_t o = placed[k];
      if (plan->tensors[o].region != region || !overlap_time(&life[o], &life[t])) {
        continue;
      }
      cand = plan->tensors[o].offset + align_up(life[o].bytes);
    }
    if (cand >= best) {
      continue;
    }
    int ok = 1;
    for (uint32_t j = 0; j < np && ok; ++j) {
      uint32_t o = placed[j];
      if (plan->tensors[o].region != region || !overlap_time(&life[o], &life[t])) {
        continue;
      }
      uint32_t a0 = plan->tensors[o].offset, a1 = a0 + align_up(life[o].bytes);
      if (cand < a1 && a0 < cand + align_up(life[t].bytes)) {
        ok = 0;
      }
    }
    if (ok) {
      best = cand;
    }
  }
  return best;
}

// Planning state of nn_plan_make: the model, the plan being filled and the tensor lifetimes.
typedef struct plan_ctx {
  nn_plan_t *plan;
  const nn_model_t *model;
  const nn_model_header_t *h;
  nn_msg_t msg;
  life_t life[NN_MAX_TENSORS];
  uint16_t order[NN_MAX_TENSORS];  // live activations by decreasing size
  uint32_t num_order;
} plan_ctx_t;

// First and last layer that touch each tensor; the input lives from layer 0, the outputs until
// the end (the SSD stage reads them).
static void plan_lifetimes(plan_ctx_t *c) {
  const nn_model_header_t *h = c->h;
  life_t *life = c->life;
  for (uint32_t i = 0; i < h->num_tensors; ++i) {
    life[i].first = -1;
    life[i].last = -1;
    life[i].bytes = nn_model_tensor_bytes(&c->model->tensors[i]);
  }
  life[h->input_tensor].first = 0;
  life[h->input_tensor].last = 0;
  for (uint32_t li = 0; li < h->num_layers; ++li) {
    const nn_model_layer_t *l = &c->model->layers[li];
    for (uint32_t k = 0; k < l->num_inputs; ++k) {
      life[nn_model_layer_input(c->model, l, k)].last = (int32_t)li;
    }
    life[l->output].first = (int32_t)li;
    if (life[l->output].last < (int32_t)li) {
      life[l->output].last = (int32_t)li;
    }
  }
  life[h->box_tensor].last = (int32_t)h->num_layers;
  life[h->score_tensor].last = (int32_t)h->num_layers;
}

// Live activations by decreasing size (insertion sort, stable by id).
static void plan_sort_by_size(plan_ctx_t *c) {
  uint32_t n = 0;
  for (uint32_t i = 0; i < c->h->num_tensors; ++i) {
    if (c->model->tensors[i].kind == NN_TENSOR_ACTIVATION && c->life[i].first >= 0) {
      uint32_t j = n++;
      while (j > 0 && c->life[c->order[j - 1]].bytes < c->life[i].bytes) {
        c->order[j] = c->order[j - 1];
        --j;
      }
      c->order[j] = (uint16_t)i;
    }
  }
  c->num_order = n;
}

// Places the k-th largest activation: in L2 if it fits the budget there, else in L3.
static void plan_place_tensor(plan_ctx_t *c, uint32_t k) {
  nn_plan_t *plan = c->plan;
  uint32_t t = c->order[k];
  uint32_t bytes = c->life[t].bytes;
  uint32_t off = place(plan, c->life, c->order, k, t, NN_REGION_L2);
  uint8_t region = NN_REGION_L2;
  if ((uint64_t)off + bytes > plan->l2_budget) {
    region = NN_REGION_L3;
    off = place(plan, c->life, c->order, k, t, NN_REGION_L3);
    plan->l3_tensors++;
  }
  plan->tensors[t].offset = off;
  plan->tensors[t].region = region;
  uint32_t end = off + align_up(bytes);
  if (region == NN_REGION_L2) {
    if (off + bytes > plan->l2_peak_bytes) {
      plan->l2_peak_bytes = off + bytes;
    }
  } else if (end > plan->l3_peak_bytes) {
    plan->l3_peak_bytes = end;
  }
}

// Tiles of layer li (0: none fits the L1 budget); RESHAPE and CONCATENATION are L2-to-L2
// copies without tiles.
static uint32_t plan_layer_tiles(plan_ctx_t *c, uint32_t li) {
  nn_plan_layer_t *pl = &c->plan->layers[li];
  switch (c->model->layers[li].op) {
    case NN_OP_CONV_2D:
    case NN_OP_DEPTHWISE_CONV_2D:
    case NN_OP_PAD:
      return plan_conv(c->model, li, c->plan->l1_budget, pl);
    case NN_OP_ADD:
    case NN_OP_LOGISTIC:
    case NN_OP_QUANTIZE:
      return plan_elems(c->model, li, c->plan->l1_budget, pl);
    default:
      pl->tiles = 0;
      return 1;
  }
}

// L3 traffic of layer li: weights, bias and requant once per inference; spilled activations
// read (the conv input once per channel chunk) and written.
static uint64_t plan_layer_l3(const plan_ctx_t *c, uint32_t li) {
  const nn_model_t *model = c->model;
  const nn_model_layer_t *l = &model->layers[li];
  const nn_plan_t *plan = c->plan;
  uint64_t l3 = 0;
  if (l->weights != NN_NO_TENSOR) {
    l3 += nn_model_tensor_bytes(&model->tensors[l->weights]) + 8u * l->requant_count;
  }
  if (l->bias != NN_NO_TENSOR) {
    l3 += nn_model_tensor_bytes(&model->tensors[l->bias]);
  }
  uint32_t reads = 1;
  if (l->op == NN_OP_CONV_2D && plan->layers[li].tile_ch > 0) {
    reads = ceil_div((uint32_t)model->tensors[l->output].dims[3], plan->layers[li].tile_ch);
  }
  for (uint32_t k = 0; k < l->num_inputs; ++k) {
    uint16_t id = nn_model_layer_input(model, l, k);
    if (plan->tensors[id].region == NN_REGION_L3) {
      l3 += (uint64_t)c->life[id].bytes * reads;
    }
  }
  if (plan->tensors[l->output].region == NN_REGION_L3) {
    l3 += c->life[l->output].bytes;
  }
  return l3;
}

static scout_status_t plan_layer(plan_ctx_t *c, uint32_t li) {
  nn_plan_t *plan = c->plan;
  nn_plan_layer_t *pl = &plan->layers[li];
  if (plan_layer_tiles(c, li) == 0) {
    nn_msg_str(&c->msg, "layer ");
    nn_msg_int(&c->msg, li);
    nn_msg_str(&c->msg, " (");
    nn_msg_str(&c->msg, nn_model_op_name(c->model->layers[li].op));
    nn_msg_str(&c->msg, "): no tiling fits the L1 budget of ");
    nn_msg_int(&c->msg, plan->l1_budget);
    nn_msg_str(&c->msg, " bytes");
    return SCOUT_ERR_NOSPACE;
  }
  if (pl->l1_bytes > plan->l1_peak_bytes) {
    plan->l1_peak_bytes = pl->l1_bytes;
  }
  plan->total_tiles += pl->tiles;
  uint64_t l3 = plan_layer_l3(c, li);
  pl->l3_bytes = (uint32_t)l3;
  plan->l3_traffic_bytes += l3;
  return SCOUT_OK;
}

scout_status_t nn_plan_make(nn_plan_t *plan, const nn_model_t *model, uint32_t l2_budget,
                            uint32_t l1_budget, char *msg, size_t msg_size) {
  plan_ctx_t c;
  nn_msg_init(&c.msg, msg, msg_size);
  if (plan == NULL || model == NULL || model->header == NULL) {
    nn_msg_str(&c.msg, "no plan or model");
    return SCOUT_ERR_ARG;
  }
  memset(plan, 0, sizeof(*plan));
  plan->l2_budget = l2_budget ? l2_budget : NN_PLAN_L2_BUDGET;
  plan->l1_budget = l1_budget ? l1_budget : NN_PLAN_L1_BUDGET;
  plan->num_layers = model->header->num_layers;
  c.plan = plan;
  c.model = model;
  c.h = model->header;
  plan_lifetimes(&c);
  plan_sort_by_size(&c);
  for (uint32_t k = 0; k < c.num_order; ++k) {
    plan_place_tensor(&c, k);
  }
  scout_status_t st = SCOUT_OK;
  for (uint32_t li = 0; li < c.h->num_layers && st == SCOUT_OK; ++li) {
    st = plan_layer(&c, li);
  }
  return st;
}
