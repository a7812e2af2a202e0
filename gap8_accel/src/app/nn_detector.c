#include "nn/nn_detector.h"

#include <string.h>

#include "nn/nn_frame.h"
#include "nn_msg.h"

nn_detector_config_t nn_detector_config_default(void) {
  nn_detector_config_t c;
  memset(&c, 0, sizeof(c));
  c.camera_w = NN_DETECTOR_CAMERA_W;
  c.camera_h = NN_DETECTOR_CAMERA_H;
  c.model_id = 0;
  c.score_threshold = NN_DETECTOR_DEFAULT_THRESHOLD;
  c.start_running = 1;
  c.status_every_frames = 0;
  c.status_every_ms = 1000;
  return c;
}

static void msg_model(nn_msg_t *m, uint32_t id, const char *what) {
  nn_msg_str(m, "model ");
  nn_msg_int(m, id);
  nn_msg_str(m, ": ");
  nn_msg_str(m, what);
}

static void msg_size(nn_msg_t *m, int32_t w, int32_t h) {
  nn_msg_int(m, w);
  nn_msg_str(m, "x");
  nn_msg_int(m, h);
}

// The camera can feed a model whose input is one frame of its size; the link carries its
// classes and its boxes (pixels of that frame).
static scout_status_t check_model(const nn_detector_config_t *c, uint32_t id, nn_engine_t *e,
                                  nn_msg_t *m) {
  const nn_model_t *model = e->model;
  const nn_model_tensor_t *in = &model->tensors[model->header->input_tensor];
  int32_t ch = nn_engine_input_channels(e);
  if (in->dtype != NN_DTYPE_INT8 || in->rank != 4 || in->dims[0] != 1) {
    msg_model(m, id, "input is not one int8 [1, H, W, C] frame");
    return SCOUT_ERR_UNSUPPORTED;
  }
  if (in->dims[1] != c->camera_h || in->dims[2] != c->camera_w ||
      model->ssd->image_h != (uint32_t)c->camera_h ||
      model->ssd->image_w != (uint32_t)c->camera_w) {
    msg_model(m, id, "input ");
    msg_size(m, in->dims[2], in->dims[1]);
    nn_msg_str(m, " (w x h) is not the camera frame ");
    msg_size(m, c->camera_w, c->camera_h);
    nn_msg_str(m, ": the camera cannot feed it");
    return SCOUT_ERR_UNSUPPORTED;
  }
  if (ch != 1 && ch != in->dims[3]) {
    msg_model(m, id, "engine input channels are neither 1 nor the model's");
    return SCOUT_ERR_UNSUPPORTED;
  }
  if (model->ssd->num_classes > LINK_MAX_CLASS) {
    msg_model(m, id, "has ");
    nn_msg_int(m, model->ssd->num_classes);
    nn_msg_str(m, " classes, the link carries at most 2");
    return SCOUT_ERR_UNSUPPORTED;
  }
  return SCOUT_OK;
}

static scout_status_t check_config(const nn_detector_config_t *c, nn_engine_t *const engines[],
                                   nn_msg_t *m) {
  if (c->camera_w < 1 || c->camera_h < 1 || c->camera_w > (int32_t)LINK_MAX_COORD ||
      c->camera_h > (int32_t)LINK_MAX_COORD) {
    nn_msg_str(m, "camera frame must be 1..4095 pixels each way");
    return SCOUT_ERR_ARG;
  }
  if (c->model_id >= LINK_MODEL_COUNT || engines[c->model_id] == NULL) {
    nn_msg_str(m, "no engine for the initial model id ");
    nn_msg_int(m, c->model_id);
    return SCOUT_ERR_ARG;
  }
  return SCOUT_OK;
}

scout_status_t nn_detector_init(nn_detector_t *det, const nn_detector_config_t *config,
                                nn_engine_t *const engines[LINK_MODEL_COUNT], char *msg,
                                size_t msg_size) {
  nn_msg_t m;
  nn_msg_init(&m, msg, msg_size);
  if (det == NULL || config == NULL || engines == NULL) {
    nn_msg_str(&m, "NULL argument");
    return SCOUT_ERR_ARG;
  }
  int8_t lut[LINK_MODEL_COUNT][256];
  memset(lut, 0, sizeof(lut));
  scout_status_t st = check_config(config, engines, &m);
  for (uint32_t id = 0; id < LINK_MODEL_COUNT && st == SCOUT_OK; ++id) {
    nn_engine_t *e = engines[id];
    if (e == NULL) {
      continue;
    }
    st = check_model(config, id, e, &m);
    if (st == SCOUT_OK &&
        nn_frame_lut(&e->model->tensors[e->model->header->input_tensor], lut[id]) != SCOUT_OK) {
      msg_model(&m, id, "input scale is not a positive float32");
      st = SCOUT_ERR_UNSUPPORTED;
    }
  }
  if (st != SCOUT_OK) {
    return st;
  }
  memset(det, 0, sizeof(*det));
  memcpy(det->lut, lut, sizeof(lut));
  det->config = *config;
  for (uint32_t id = 0; id < LINK_MODEL_COUNT; ++id) {
    det->engines[id] = engines[id];
  }
  det->model_id = config->model_id;
  det->threshold = config->score_threshold;
  det->state = config->start_running ? LINK_DETECTOR_RUNNING : LINK_DETECTOR_STOPPED;
  det->error = "";
  link_decoder_init(&det->rx);
  return SCOUT_OK;
}

static uint16_t bump(uint16_t counter) {
  return counter == UINT16_MAX ? counter : (uint16_t)(counter + 1u);
}

static uint8_t link_score(int32_t score_q16) {
  int32_t s = score_q16 < 0 ? 0 : score_q16 > 65536 ? 65536 : score_q16;
  int32_t v = (s * 255 + 32768) >> 16;
  return (uint8_t)v;
}

static uint16_t clip(int32_t v, int32_t hi) {
  return (uint16_t)(v < 0 ? 0 : v > hi ? hi : v);
}

// Detections are sorted by score and the link score is monotonic, so the kept boxes are a
// prefix of them.
void nn_detector_convert(const nn_detector_t *det, const nn_ssd_detection_t *d, int32_t n,
                         link_detections_t *msg) {
  int32_t w = det->config.camera_w, h = det->config.camera_h;
  msg->count = 0;
  for (int32_t k = 0; k < n && msg->count < LINK_MAX_BOXES; ++k) {
    uint8_t score = link_score(d[k].score_q16);
    if (score < det->threshold) {
      break;
    }
    link_box_t *b = &msg->boxes[msg->count++];
    b->class_id = (uint8_t)(d[k].class_id + 1);
    b->score = score;
    b->ymin = clip(d[k].box_px[0], h);
    b->xmin = clip(d[k].box_px[1], w);
    b->ymax = clip(d[k].box_px[2], h);
    b->xmax = clip(d[k].box_px[3], w);
  }
}

// One inference of the selected model on the frame, detections into det->last.
static scout_status_t run_model(nn_detector_t *det, const uint8_t *gray, uint32_t frame_id,
                                uint32_t capture_ms) {
  nn_engine_t *e = det->engines[det->model_id];
  size_t pixels = (size_t)det->config.camera_w * (size_t)det->config.camera_h;
  scout_status_t st = nn_frame_to_input(gray, pixels, det->lut[det->model_id],
                                        nn_engine_input_channels(e), nn_engine_input(e));
  if (st == SCOUT_OK) {
    st = det->config.run != NULL ? det->config.run(e, det->config.run_user) : nn_engine_run(e);
  }
  nn_ssd_detection_t d[LINK_MAX_BOXES];
  int32_t n = 0;
  if (st == SCOUT_OK) {
    st = nn_engine_detect(e, d, (int32_t)LINK_MAX_BOXES, &n);
  }
  if (st != SCOUT_OK) {
    det->inference_errors = bump(det->inference_errors);
    det->error = "inference failed";
    return st;
  }
  memset(&det->last, 0, sizeof(det->last));
  det->last.frame_id = frame_id;
  det->last.timestamp_ms = capture_ms;
  nn_detector_convert(det, d, n, &det->last);
  det->frames++;
  return SCOUT_OK;
}

static scout_status_t send_packet(nn_detector_t *det, const link_packet_t *pkt, uint8_t *out,
                                  size_t cap, size_t *written) {
  size_t n = 0;
  scout_status_t st = link_frame_encode(pkt, out, cap, &n);
  if (st != SCOUT_OK) {
    det->link_errors = bump(det->link_errors);
    det->error = "output buffer too small for the link frame";
    return st;
  }
  *written += n;
  return SCOUT_OK;
}

static scout_status_t send_detections(nn_detector_t *det, uint8_t *out, size_t cap,
                                      size_t *written) {
  link_packet_t pkt;
  scout_status_t st = link_detections_encode(&det->last, &pkt);
  if (st != SCOUT_OK) {
    det->link_errors = bump(det->link_errors);
    det->error = "detections do not fit the link message";
    return st;
  }
  return send_packet(det, &pkt, out, cap, written);
}

static scout_status_t check_frame(nn_detector_t *det, const uint8_t *gray, int32_t width,
                                  int32_t height) {
  if (gray == NULL || width != det->config.camera_w || height != det->config.camera_h) {
    det->camera_errors = bump(det->camera_errors);
    det->error = gray == NULL ? "no frame" : "frame size is not the model input's W x H";
    return SCOUT_ERR_ARG;
  }
  return SCOUT_OK;
}

scout_status_t nn_detector_process(nn_detector_t *det, const uint8_t *gray, int32_t width,
                                   int32_t height, uint32_t capture_ms, uint8_t *out, size_t cap,
                                   size_t *written) {
  if (det == NULL || out == NULL || written == NULL) {
    return SCOUT_ERR_ARG;
  }
  *written = 0;
  det->error = "";
  uint32_t frame_id = det->frame_id++;
  scout_status_t st = SCOUT_OK;
  if (det->state == LINK_DETECTOR_ERROR) {
    det->error = "the selected model is not loaded";
    st = SCOUT_ERR_STATE;
  } else if (det->state == LINK_DETECTOR_RUNNING) {
    st = check_frame(det, gray, width, height);
    if (st == SCOUT_OK) {
      st = run_model(det, gray, frame_id, capture_ms);
    }
    if (st == SCOUT_OK) {
      st = send_detections(det, out, cap, written);
    }
  }
  size_t hb = 0;
  scout_status_t hs = nn_detector_tick(det, capture_ms, out + *written, cap - *written, &hb);
  *written += hb;
  return st != SCOUT_OK ? st : hs;
}

void nn_detector_status(const nn_detector_t *det, link_status_t *s) {
  memset(s, 0, sizeof(*s));
  s->model_id = det->model_id;
  s->state = det->state;
  s->score_threshold = det->threshold;
  s->frames = det->frames;
  s->fps_x100 = det->fps_x100;
  s->uptime_ms = det->now_ms;
  s->camera_errors = det->camera_errors;
  s->inference_errors = det->inference_errors;
  s->link_errors = det->link_errors;
}

static int heartbeat_due(const nn_detector_t *det, uint32_t now_ms) {
  const nn_detector_config_t *c = &det->config;
  return det->status_pending ||
         (c->status_every_frames > 0 &&
          det->frames - det->status_frames >= c->status_every_frames) ||
         (c->status_every_ms > 0 && now_ms - det->status_ms >= c->status_every_ms);
}

// Frames per second x 100 over the window since the last heartbeat (kept when it is empty).
static void update_fps(nn_detector_t *det, uint32_t now_ms) {
  uint32_t dt = now_ms - det->status_ms;
  if (dt == 0) {
    return;
  }
  uint64_t v = ((uint64_t)(det->frames - det->status_frames) * 100000u + dt / 2u) / dt;
  det->fps_x100 = (uint16_t)(v > UINT16_MAX ? UINT16_MAX : v);
}

scout_status_t nn_detector_tick(nn_detector_t *det, uint32_t now_ms, uint8_t *out, size_t cap,
                                size_t *written) {
  if (det == NULL || written == NULL || (out == NULL && cap > 0)) {
    return SCOUT_ERR_ARG;
  }
  *written = 0;
  det->now_ms = now_ms;
  if (!heartbeat_due(det, now_ms)) {
    return SCOUT_OK;
  }
  update_fps(det, now_ms);
  link_status_t s;
  nn_detector_status(det, &s);
  link_packet_t pkt;
  scout_status_t st = link_status_encode(&s, &pkt);
  if (st == SCOUT_OK) {
    st = send_packet(det, &pkt, out, cap, written);
  }
  if (st == SCOUT_OK) {
    det->status_pending = 0;
    det->status_ms = now_ms;
    det->status_frames = det->frames;
  }
  return st;
}

static scout_status_t apply(nn_detector_t *det, const link_command_t *c) {
  switch (c->command) {
    case LINK_CMD_START:
      det->state =
          det->engines[det->model_id] != NULL ? LINK_DETECTOR_RUNNING : LINK_DETECTOR_ERROR;
      return SCOUT_OK;
    case LINK_CMD_STOP:
      det->state = LINK_DETECTOR_STOPPED;
      return SCOUT_OK;
    case LINK_CMD_SELECT_MODEL:
      if (det->engines[c->arg] == NULL) {
        det->error = "SELECT_MODEL: that model is not loaded on this GAP8";
        return SCOUT_ERR_RANGE;
      }
      det->model_id = c->arg;
      if (det->state == LINK_DETECTOR_ERROR) {
        det->state = LINK_DETECTOR_RUNNING;
      }
      return SCOUT_OK;
    default:  // LINK_CMD_SET_THRESHOLD: link_command_decode admits nothing else
      det->threshold = c->arg;
      return SCOUT_OK;
  }
}

scout_status_t nn_detector_command(nn_detector_t *det, const link_packet_t *pkt) {
  if (det == NULL || pkt == NULL) {
    return SCOUT_ERR_ARG;
  }
  link_command_t c;
  scout_status_t st = link_command_decode(pkt, &c);
  if (st != SCOUT_OK) {
    det->error = "not a valid command packet";
  } else {
    st = apply(det, &c);
  }
  if (st != SCOUT_OK) {
    det->link_errors = bump(det->link_errors);
  }
  det->status_pending = 1;
  return st;
}

scout_status_t nn_detector_receive(nn_detector_t *det, const uint8_t *bytes, size_t n) {
  if (det == NULL || (bytes == NULL && n > 0)) {
    return SCOUT_ERR_ARG;
  }
  scout_status_t last = SCOUT_OK;
  for (size_t i = 0; i < n; ++i) {
    link_packet_t pkt;
    scout_status_t st = link_decoder_feed(&det->rx, bytes[i], &pkt);
    if (st == SCOUT_OK) {
      st = nn_detector_command(det, &pkt);
    } else if (st != SCOUT_ERR_EMPTY) {
      det->link_errors = bump(det->link_errors);
      det->error = "corrupted UART frame";
    }
    if (st != SCOUT_OK && st != SCOUT_ERR_EMPTY) {
      last = st;
    }
  }
  return last;
}
