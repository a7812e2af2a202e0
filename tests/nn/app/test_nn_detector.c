// The GAP8 application (nn_detector) on the committed tiny SSD (48x64): frame -> link bytes ->
// the streaming decoder gives the detections nn_engine_detect gives on the same input, with
// the documented conversion; the pixel table matches the double formula of scout-nn; wrong
// frames, models the camera cannot feed, the threshold, commands and the heartbeat.
#include <string.h>

#include "nn/nn_cluster.h"
#include "nn/nn_detector.h"
#include "nn/nn_frame.h"
#include "ssd_tiny_data.h"
#include "unit.h"

#define TINY_W 64
#define TINY_H 48

static nn_model_t model;
static nn_plan_t plan;
static nn_engine_t engine;
static _Alignas(16) uint8_t arena[1024 * 1024];
static uint8_t frame[TINY_W * TINY_H];
static char msg[256];

static int contains(const char *s, const char *part) {
  size_t n = strlen(part), len = strlen(s);
  for (size_t i = 0; i + n <= len; ++i) {
    if (memcmp(s + i, part, n) == 0) {
      return 1;
    }
  }
  return 0;
}

// A deterministic frame with structure (gradient + a bright square + noise).
static void make_frame(uint32_t seed) {
  for (int32_t y = 0; y < TINY_H; ++y) {
    for (int32_t x = 0; x < TINY_W; ++x) {
      seed = seed * 1664525u + 1013904223u;
      int32_t v = x * 3 + y * 2 + (int32_t)(seed >> 28);
      if (x > 20 && x < 40 && y > 10 && y < 30) {
        v = 230;
      }
      frame[y * TINY_W + x] = (uint8_t)(v > 255 ? 255 : v);
    }
  }
}

static int setup_engine(void) {
  if (!UT_EQ(nn_model_load(&model, ssd_tiny_model, ssd_tiny_model_size, msg, sizeof(msg)),
             SCOUT_OK) ||
      !UT_EQ(nn_plan_make(&plan, &model, 0, 0, msg, sizeof(msg)), SCOUT_OK)) {
    return 0;
  }
  nn_engine_options_t o = nn_engine_options_default();
  return UT_EQ(nn_engine_init(&engine, &model, &plan, &o, arena, sizeof(arena), msg, sizeof(msg)),
               SCOUT_OK);
}

static nn_detector_config_t tiny_config(void) {
  nn_detector_config_t c = nn_detector_config_default();
  c.camera_w = TINY_W;
  c.camera_h = TINY_H;
  c.score_threshold = 0;
  c.status_every_ms = 0;  // no heartbeat unless a test asks for one
  return c;
}

static int setup(nn_detector_t *det, const nn_detector_config_t *c) {
  if (!setup_engine()) {
    return 0;
  }
  nn_engine_t *engines[LINK_MODEL_COUNT] = {&engine, NULL, NULL};
  int ok = UT_EQ(nn_detector_init(det, c, engines, msg, sizeof(msg)), SCOUT_OK);
  if (!ok) {
    ut_print(msg);
  }
  return ok;
}

// The engine run by hand on the frame: the reference detections.
static int32_t reference(nn_ssd_detection_t *d, int32_t cap) {
  int8_t lut[256];
  const nn_model_tensor_t *in = &model.tensors[model.header->input_tensor];
  UT_EQ(nn_frame_lut(in, lut), SCOUT_OK);
  UT_EQ(nn_frame_to_input(frame, sizeof(frame), lut, in->dims[3], nn_engine_input(&engine)),
        SCOUT_OK);
  UT_EQ(nn_engine_run(&engine), SCOUT_OK);
  int32_t n = 0;
  UT_EQ(nn_engine_detect(&engine, d, cap, &n), SCOUT_OK);
  return n;
}

static int32_t clip(int32_t v, int32_t hi) {
  return v < 0 ? 0 : v > hi ? hi : v;
}

// Decodes every frame of `bytes`: detections into *dets (count of them returned in *nd),
// status into *status (count in *ns).
static void decode_all(const uint8_t *bytes, size_t n, link_detections_t *dets, int *nd,
                       link_status_t *status, int *ns) {
  link_decoder_t dec;
  link_decoder_init(&dec);
  *nd = 0;
  *ns = 0;
  for (size_t i = 0; i < n; ++i) {
    link_packet_t pkt;
    if (link_decoder_feed(&dec, bytes[i], &pkt) != SCOUT_OK) {
      continue;
    }
    UT_EQ(pkt.route.source, LINK_TARGET_GAP8);
    UT_EQ(pkt.route.destination, LINK_TARGET_STM32);
    UT_EQ(pkt.route.function, LINK_FUNC_APP);
    if (pkt.data[0] == LINK_MSG_DETECTIONS) {
      UT_EQ(link_detections_decode(&pkt, dets), SCOUT_OK);
      ++*nd;
    } else {
      UT_EQ(link_status_decode(&pkt, status), SCOUT_OK);
      ++*ns;
    }
  }
  UT_EQ(dec.stats.bad_checksum + dec.stats.bad_length + dec.stats.garbage_bytes, 0);
}

static void expect_boxes(const link_detections_t *got, const nn_ssd_detection_t *d, int32_t n,
                         uint8_t threshold) {
  int32_t kept = 0;
  for (int32_t k = 0; k < n && kept < (int32_t)LINK_MAX_BOXES; ++k) {
    int32_t score = (d[k].score_q16 * 255 + 32768) >> 16;
    if (score < threshold) {
      break;
    }
    const link_box_t *b = &got->boxes[kept++];
    UT_EQ(b->class_id, d[k].class_id + 1);
    UT_EQ(b->score, score);
    UT_EQ(b->ymin, clip(d[k].box_px[0], TINY_H));
    UT_EQ(b->xmin, clip(d[k].box_px[1], TINY_W));
    UT_EQ(b->ymax, clip(d[k].box_px[2], TINY_H));
    UT_EQ(b->xmax, clip(d[k].box_px[3], TINY_W));
  }
  UT_EQ(got->count, kept);
}

// C's round() (half away from zero) without libm: a - trunc(a) is exact in double.
static double c_round(double x) {
  double a = x < 0 ? -x : x;
  if (a >= 4503599627370496.0) {  // 2^52: already an integer
    return x;
  }
  double t = (double)(int64_t)a;
  t += a - t >= 0.5 ? 1.0 : 0.0;
  return x < 0 ? -t : t;
}

static void test_lut_matches_double_formula(void) {
  nn_model_tensor_t t;
  memset(&t, 0, sizeof(t));
  t.dtype = NN_DTYPE_INT8;
  int8_t lut[256];
  // scale 2^-7, zero point 0: -1 -> -128, +1 -> 128 saturates, 128 -> 1/255 * 128 = 0.502 -> 1
  t.scale_bits = 0x3C000000u;
  UT_EQ(nn_frame_lut(&t, lut), SCOUT_OK);
  UT_EQ(lut[0], -128);
  UT_EQ(lut[255], 127);
  UT_EQ(lut[128], 1);
  UT_EQ(lut[127], -1);
  t.zero_point = -1;
  t.scale_bits = 0x3C008081u;  // 0.0078431377 = float(2 / 255)
  UT_EQ(nn_frame_lut(&t, lut), SCOUT_OK);
  UT_EQ(lut[0], -128);
  UT_EQ(lut[255], 126);
  t.scale_bits = 0xBC000000u;  // negative scale
  UT_EQ(nn_frame_lut(&t, lut), SCOUT_ERR_ARG);
  t.scale_bits = 0x7F800000u;  // infinity
  UT_EQ(nn_frame_lut(&t, lut), SCOUT_ERR_ARG);
  t.scale_bits = 0x3C000000u;
  t.dtype = NN_DTYPE_INT32;
  UT_EQ(nn_frame_lut(&t, lut), SCOUT_ERR_ARG);
  // scout-nn's formula (port/host/nn_image.c) over 4000 scales in [2^-20, 1) and zero points,
  // in double on every platform (soft-float on RV32), with C's round().
  uint32_t seed = 99u, mismatches = 0, refused = 0;
  t.dtype = NN_DTYPE_INT8;
  for (int k = 0; k < 4000; ++k) {
    seed = seed * 1664525u + 1013904223u;
    uint32_t bits = (uint32_t)(107 + (seed >> 27) % 20) << 23 | ((seed * 2654435761u) >> 9);
    t.scale_bits = bits;
    t.zero_point = (int32_t)(seed & 0xFF) - 128;
    float scale;
    memcpy(&scale, &bits, sizeof(scale));
    refused += nn_frame_lut(&t, lut) != SCOUT_OK;
    for (int p = 0; p < 256; ++p) {
      double q = c_round((p / 127.5 - 1.0) / (double)scale) + t.zero_point;
      int8_t want = (int8_t)(q < -128 ? -128 : q > 127 ? 127 : q);
      mismatches += lut[p] != want;
    }
  }
  UT_EQ(refused, 0);
  UT_EQ(mismatches, 0);
}

static scout_status_t counting_run(nn_engine_t *e, void *user) {
  ++*(uint32_t *)user;
  return nn_engine_run(e);
}

static void test_frame_to_link_equals_engine(void) {
  nn_detector_t det;
  nn_detector_config_t c = tiny_config();
  uint32_t runs = 0;
  c.run = counting_run;  // the GAP8 port's seam: inference on the cluster
  c.run_user = &runs;
  if (!setup(&det, &c)) {
    return;
  }
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    make_frame(seed);
    nn_ssd_detection_t d[100];
    int32_t n = reference(d, 100);
    UT_CHECK(n > 0);
    uint8_t out[NN_DETECTOR_OUT_MAX];
    size_t w = 0;
    UT_EQ(nn_detector_process(&det, frame, TINY_W, TINY_H, 1000u * seed, out, sizeof(out), &w),
          SCOUT_OK);
    link_detections_t got;
    link_status_t s;
    int nd = 0, ns = 0;
    decode_all(out, w, &got, &nd, &s, &ns);
    UT_EQ(nd, 1);
    UT_EQ(ns, 0);
    UT_EQ(got.frame_id, seed - 1);
    UT_EQ(got.timestamp_ms, 1000u * seed);
    expect_boxes(&got, d, n, 0);
    UT_EQ(det.frames, seed);
    UT_EQ(runs, seed);
  }
}

static void test_wrong_frame_and_model_rejected(void) {
  nn_detector_t det;
  nn_detector_config_t c = tiny_config();
  if (!setup(&det, &c)) {
    return;
  }
  uint8_t out[NN_DETECTOR_OUT_MAX];
  size_t w = 99;
  make_frame(1);
  UT_EQ(nn_detector_process(&det, frame, TINY_W - 1, TINY_H, 5, out, sizeof(out), &w),
        SCOUT_ERR_ARG);
  UT_EQ(w, 0);
  UT_EQ(nn_detector_process(&det, frame, TINY_H, TINY_W, 5, out, sizeof(out), &w), SCOUT_ERR_ARG);
  UT_CHECK(contains(det.error, "frame size"));
  UT_EQ(nn_detector_process(&det, NULL, TINY_W, TINY_H, 5, out, sizeof(out), &w), SCOUT_ERR_ARG);
  UT_EQ(det.camera_errors, 3);
  UT_EQ(det.frames, 0);
  // Too small an output buffer: the detections frame does not fit.
  UT_EQ(nn_detector_process(&det, frame, TINY_W, TINY_H, 5, out, 10, &w), SCOUT_ERR_NOSPACE);
  UT_EQ(det.link_errors, 1);
  // The default 320x240 camera cannot feed the 64x48 model.
  nn_detector_config_t cam = nn_detector_config_default();
  nn_engine_t *engines[LINK_MODEL_COUNT] = {&engine, NULL, NULL};
  UT_EQ(nn_detector_init(&det, &cam, engines, msg, sizeof(msg)), SCOUT_ERR_UNSUPPORTED);
  UT_CHECK(contains(msg, "model 0: input 64x48 (w x h) is not the camera frame 320x240"));
  // No engine for the initial model, a bad camera size.
  cam = tiny_config();
  cam.model_id = 1;
  UT_EQ(nn_detector_init(&det, &cam, engines, msg, sizeof(msg)), SCOUT_ERR_ARG);
  UT_CHECK(contains(msg, "no engine for the initial model id 1"));
  cam = tiny_config();
  cam.camera_w = 5000;
  UT_EQ(nn_detector_init(&det, &cam, engines, msg, sizeof(msg)), SCOUT_ERR_ARG);
}

static void test_threshold(void) {
  nn_detector_t det;
  nn_detector_config_t c = tiny_config();
  if (!setup(&det, &c)) {
    return;
  }
  make_frame(2);
  nn_ssd_detection_t d[100];
  int32_t n = reference(d, 100);
  UT_CHECK(n >= 2);
  // Thresholds at, just above and below the scores the boxes get, and the extremes.
  int32_t last = (d[n < 10 ? n - 1 : 9].score_q16 * 255 + 32768) >> 16;
  int32_t first = (d[0].score_q16 * 255 + 32768) >> 16;
  int32_t thr[] = {0, last, last + 1, first, first + 1, 255};
  for (size_t i = 0; i < UT_COUNT(thr); ++i) {
    det.threshold = (uint8_t)(thr[i] > 255 ? 255 : thr[i]);
    uint8_t out[NN_DETECTOR_OUT_MAX];
    size_t w = 0;
    UT_EQ(nn_detector_process(&det, frame, TINY_W, TINY_H, 7, out, sizeof(out), &w), SCOUT_OK);
    link_detections_t got;
    link_status_t s;
    int nd = 0, ns = 0;
    decode_all(out, w, &got, &nd, &s, &ns);
    UT_EQ(nd, 1);
    expect_boxes(&got, d, n, det.threshold);
    for (uint32_t k = 0; k < got.count; ++k) {
      UT_CHECK(got.boxes[k].score >= det.threshold);
    }
  }
}

// Scores spread over 0..1 (random weights saturate the real model's): a partial cut.
static void test_convert_threshold_and_clip(void) {
  nn_detector_t det;
  nn_detector_config_t c = tiny_config();
  if (!setup(&det, &c)) {
    return;
  }
  nn_ssd_detection_t d[12];
  memset(d, 0, sizeof(d));
  for (int32_t k = 0; k < 12; ++k) {
    d[k].score_q16 = 65536 - k * 6000;  // 255, 232, 208, ... link scores
    d[k].class_id = k & 1;
    d[k].box_px[0] = -3 + k;
    d[k].box_px[1] = 5;
    d[k].box_px[2] = 40;
    d[k].box_px[3] = 70 + k;  // beyond the 64-pixel frame
  }
  link_detections_t m;
  det.threshold = 0;
  nn_detector_convert(&det, d, 12, &m);
  UT_EQ(m.count, LINK_MAX_BOXES);  // at most 10 of the 12
  UT_EQ(m.boxes[0].score, 255);
  UT_EQ(m.boxes[1].score, (59536 * 255 + 32768) >> 16);
  UT_EQ(m.boxes[1].class_id, 2);
  UT_EQ(m.boxes[0].class_id, 1);
  UT_EQ(m.boxes[0].ymin, 0);
  UT_EQ(m.boxes[3].ymin, 0);
  UT_EQ(m.boxes[4].ymin, 1);
  UT_EQ(m.boxes[0].xmax, TINY_W);
  UT_EQ(m.boxes[0].ymax, 40);
  det.threshold = 200;  // 65536 - 2 * 6000 -> 208 kept, 65536 - 3 * 6000 -> 185 not
  nn_detector_convert(&det, d, 12, &m);
  UT_EQ(m.count, 3);
  det.threshold = 208;
  nn_detector_convert(&det, d, 12, &m);
  UT_EQ(m.count, 3);
  det.threshold = 209;
  nn_detector_convert(&det, d, 12, &m);
  UT_EQ(m.count, 2);
}

static link_packet_t command(uint8_t cmd, uint8_t arg) {
  link_command_t c = {cmd, arg};
  link_packet_t pkt;
  UT_EQ(link_command_encode(&c, &pkt), SCOUT_OK);
  return pkt;
}

// Runs one frame and decodes what comes out.
static void step(nn_detector_t *det, uint32_t t_ms, int *nd, int *ns, link_status_t *s) {
  uint8_t out[NN_DETECTOR_OUT_MAX];
  size_t w = 0;
  link_detections_t got;
  nn_detector_process(det, frame, TINY_W, TINY_H, t_ms, out, sizeof(out), &w);
  decode_all(out, w, &got, nd, s, ns);
}

static void test_commands(void) {
  nn_detector_t det;
  nn_detector_config_t c = tiny_config();
  c.start_running = 0;
  if (!setup(&det, &c)) {
    return;
  }
  make_frame(3);
  int nd = 0, ns = 0;
  link_status_t s;
  step(&det, 10, &nd, &ns, &s);  // stopped: nothing runs, nothing is sent
  UT_EQ(nd + ns, 0);
  UT_EQ(det.frames, 0);
  // START over the UART bytes: runs, and the next output carries a heartbeat.
  link_packet_t pkt = command(LINK_CMD_START, 0);
  uint8_t bytes[LINK_FRAME_MAX];
  size_t n = 0;
  UT_EQ(link_frame_encode(&pkt, bytes, sizeof(bytes), &n), SCOUT_OK);
  UT_EQ(nn_detector_receive(&det, bytes, n), SCOUT_OK);
  step(&det, 20, &nd, &ns, &s);
  UT_EQ(nd, 1);
  UT_EQ(ns, 1);
  UT_EQ(s.state, LINK_DETECTOR_RUNNING);
  UT_EQ(s.frames, 1);
  UT_EQ(s.uptime_ms, 20);
  // SET_THRESHOLD is applied and reported.
  pkt = command(LINK_CMD_SET_THRESHOLD, 200);
  UT_EQ(nn_detector_command(&det, &pkt), SCOUT_OK);
  UT_EQ(det.threshold, 200);
  step(&det, 30, &nd, &ns, &s);
  UT_EQ(ns, 1);
  UT_EQ(s.score_threshold, 200);
  // SELECT_MODEL of a model this GAP8 has not loaded: refused, counted, model unchanged.
  pkt = command(LINK_CMD_SELECT_MODEL, 2);
  UT_EQ(nn_detector_command(&det, &pkt), SCOUT_ERR_RANGE);
  UT_EQ(det.model_id, 0);
  UT_EQ(det.link_errors, 1);
  pkt = command(LINK_CMD_SELECT_MODEL, 0);
  UT_EQ(nn_detector_command(&det, &pkt), SCOUT_OK);
  // A detections packet is not a command; a corrupted frame is counted by the decoder.
  link_detections_t none;
  memset(&none, 0, sizeof(none));
  UT_EQ(link_detections_encode(&none, &pkt), SCOUT_OK);
  UT_CHECK(nn_detector_command(&det, &pkt) != SCOUT_OK);
  UT_EQ(det.link_errors, 2);
  pkt = command(LINK_CMD_STOP, 0);
  UT_EQ(link_frame_encode(&pkt, bytes, sizeof(bytes), &n), SCOUT_OK);
  bytes[n - 1] ^= 0x5A;
  UT_EQ(nn_detector_receive(&det, bytes, n), SCOUT_ERR_CHECKSUM);
  UT_EQ(det.link_errors, 3);
  UT_EQ(det.state, LINK_DETECTOR_RUNNING);
  bytes[n - 1] ^= 0x5A;
  UT_EQ(nn_detector_receive(&det, bytes, n), SCOUT_OK);
  UT_EQ(det.state, LINK_DETECTOR_STOPPED);
  step(&det, 40, &nd, &ns, &s);
  UT_EQ(nd, 0);
  UT_EQ(ns, 1);
  UT_EQ(s.state, LINK_DETECTOR_STOPPED);
  UT_EQ(s.link_errors, 3);
  UT_EQ(s.frames, 2);
}

static void test_heartbeat(void) {
  nn_detector_t det;
  nn_detector_config_t c = tiny_config();
  c.status_every_ms = 1000;
  if (!setup(&det, &c)) {
    return;
  }
  make_frame(4);
  // Frames every 250 ms: a heartbeat with the frames of the last second, 4.00 fps.
  int beats = 0;
  link_status_t s, last;
  memset(&last, 0, sizeof(last));
  for (uint32_t k = 1; k <= 8; ++k) {
    int nd = 0, ns = 0;
    step(&det, 250u * k, &nd, &ns, &s);
    UT_EQ(nd, 1);
    if (ns == 1) {
      ++beats;
      last = s;
      UT_EQ(k % 4, 0);
    }
  }
  UT_EQ(beats, 2);
  UT_EQ(last.frames, 8);
  UT_EQ(last.fps_x100, 400);
  UT_EQ(last.uptime_ms, 2000);
  // By count: every 3 frames; tick alone sends when the time is due.
  det.config.status_every_ms = 0;
  det.config.status_every_frames = 3;
  beats = 0;
  for (uint32_t k = 9; k <= 14; ++k) {
    int nd = 0, ns = 0;
    step(&det, 250u * k, &nd, &ns, &s);
    beats += ns;
  }
  UT_EQ(beats, 2);
  det.config.status_every_ms = 500;
  uint8_t out[NN_DETECTOR_OUT_MAX];
  size_t w = 0;
  UT_EQ(nn_detector_tick(&det, 3700, out, sizeof(out), &w), SCOUT_OK);
  UT_EQ(w, 0);
  UT_EQ(nn_detector_tick(&det, 4000, out, sizeof(out), &w), SCOUT_OK);
  UT_EQ(w, 5u + LINK_STATUS_SIZE);
  UT_EQ(nn_detector_tick(&det, 4100, out, 4, &w), SCOUT_OK);  // not due: no bytes needed
  UT_EQ(nn_detector_tick(&det, 4600, out, 4, &w), SCOUT_ERR_NOSPACE);
}

int main(void) {
  static const ut_case_t cases[] = {
      UT_CASE(test_lut_matches_double_formula),
      UT_CASE(test_frame_to_link_equals_engine),
      UT_CASE(test_wrong_frame_and_model_rejected),
      UT_CASE(test_threshold),
      UT_CASE(test_convert_threshold_and_clip),
      UT_CASE(test_commands),
      UT_CASE(test_heartbeat),
  };
  return ut_run("nn_detector", cases, UT_COUNT(cases));
}
