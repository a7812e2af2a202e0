// libFuzzer target: the bytes are records, each a tag byte and its payload: 0 a pose (time step,
// raw x, y, z, yaw floats, front range and status), 1 a chunk of UART bytes for the link decoder,
// 2 a raw packet (function, version, length, data), 3 a raw box with a capture delay. After every
// record the map must hold at most TARGET_MAP_MAX_TARGETS targets, each of a valid class with at
// least one sighting and a finite position and variance; a violation aborts. Seeds:
// corpus_target_link/ (heartbeat + detection streams, written by make_corpus_target_link.py).
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "explore/target_link.h"
#include "explore/target_map.h"
#include "scout/angle.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static float rd_f32(const uint8_t *p) {
  float f;
  memcpy(&f, p, sizeof f);
  return f;
}

static void check(const target_map_t *tm) {
  if (target_map_count(tm) > TARGET_MAP_MAX_TARGETS) {
    abort();
  }
  for (uint32_t i = 0; i < target_map_count(tm); ++i) {
    const target_map_target_t *t = target_map_get(tm, i);
    const int ok = t != NULL && t->class_id >= 1u && t->class_id <= TARGET_MAP_CLASSES &&
                   t->sightings >= 1u && angle_isfinite(t->x) && angle_isfinite(t->y) &&
                   angle_isfinite(t->var_m2) && t->var_m2 >= 0.0f;
    if (!ok) {
      abort();
    }
  }
}

typedef struct fuzz_ctx {
  target_map_t map;
  target_link_t link;
  uint32_t now;
  const uint8_t *p;
  size_t left;
} fuzz_ctx_t;

static void do_pose(fuzz_ctx_t *c) {
  const uint8_t *p = c->p;
  c->now += (p[0] & 0x80u) != 0u ? (uint32_t) - (int32_t)(p[0] & 0x7Fu) : p[0];
  explore_state_t s = {rd_f32(p + 1), rd_f32(p + 5), rd_f32(p + 9), rd_f32(p + 13), 0.0f, 0.0f};
  explore_tof_reading_t front = {(uint16_t)(p[17] | p[18] << 8), p[19], 0u};
  (void)target_map_push_pose(&c->map, c->now, &s, &front);
}

static void do_packet(fuzz_ctx_t *c, size_t n) {
  link_packet_t pkt;
  memset(&pkt, 0, sizeof pkt);
  pkt.route.function = c->p[0];
  pkt.route.version = c->p[1];
  pkt.length = (uint8_t)(n - 3u);
  memcpy(pkt.data, c->p + 3, n - 3u);
  (void)target_link_packet(&c->link, &c->map, &pkt, c->now);
}

static void do_box(fuzz_ctx_t *c) {
  const uint8_t *p = c->p;
  const link_box_t box = {p[0],
                          p[1],
                          (uint16_t)(p[2] | p[3] << 8),
                          (uint16_t)(p[4] | p[5] << 8),
                          (uint16_t)(p[6] | p[7] << 8),
                          (uint16_t)(p[8] | p[9] << 8)};
  (void)target_map_add_box(&c->map, &box, c->now - p[10]);
}

// One record; false when the input is used up.
static int step(fuzz_ctx_t *c) {
  if (c->left < 2u) {
    return 0;
  }
  const uint8_t tag = c->p[0];
  ++c->p;
  --c->left;
  size_t n = 0;
  switch (tag % 4u) {
    case 0:
      n = 20u;
      if (c->left >= n) {
        do_pose(c);
      }
      break;
    case 1:
      n = 1u + c->p[0];
      n = n < c->left ? n : c->left;
      (void)target_link_feed(&c->link, &c->map, c->p + 1, n - 1u, c->now);
      break;
    case 2:
      n = 3u + (c->left > 3u ? c->p[2] % (LINK_MAX_DATA + 1u) : 0u);
      if (c->left >= n) {
        do_packet(c, n);
      }
      break;
    default:
      n = 11u;
      if (c->left >= n) {
        do_box(c);
      }
      break;
  }
  n = n < c->left ? n : c->left;
  c->p += n;
  c->left -= n;
  return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static fuzz_ctx_t c;
  target_map_config_t cfg;
  target_map_config_default(&cfg);
  if (target_map_init(&c.map, &cfg) != SCOUT_OK) {
    abort();
  }
  target_link_init(&c.link);
  c.now = 1000u;
  c.p = data;
  c.left = size;
  while (step(&c)) {
    check(&c.map);
  }
  return 0;
}
