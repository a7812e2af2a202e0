// CPX framing follows the Crazyflie / AI-deck UART transport: the route header is the packed
// bit-field struct of the CPX sources (GCC, little-endian: first field in the low bits), and the
// XOR checksum covers every byte from the start byte to the last data byte.
#include "scout/link.h"

#define LINK_HEADER_SIZE 2u

static void link_put_u16(uint8_t *p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
}

static void link_put_u32(uint8_t *p, uint32_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)((v >> 8) & 0xFFu);
  p[2] = (uint8_t)((v >> 16) & 0xFFu);
  p[3] = (uint8_t)(v >> 24);
}

static uint16_t link_get_u16(const uint8_t *p) {
  return (uint16_t)(p[0] | ((unsigned)p[1] << 8));
}

static uint32_t link_get_u32(const uint8_t *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

// Two 12-bit values as one little-endian 24-bit field: v = a | b << 12.
static void link_put_pair12(uint8_t *p, uint16_t a, uint16_t b) {
  const uint32_t v = (uint32_t)a | ((uint32_t)b << 12);
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)((v >> 8) & 0xFFu);
  p[2] = (uint8_t)((v >> 16) & 0xFFu);
}

static void link_get_pair12(const uint8_t *p, uint16_t *a, uint16_t *b) {
  const uint32_t v = (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16);
  *a = (uint16_t)(v & 0xFFFu);
  *b = (uint16_t)(v >> 12);
}

scout_status_t link_route_pack(const link_route_t *route, uint8_t out[2]) {
  if (route == NULL || out == NULL) {
    return SCOUT_ERR_ARG;
  }
  if (route->destination > 7u || route->source > 7u || route->function > 63u ||
      route->version > 3u) {
    return SCOUT_ERR_RANGE;
  }
  out[0] =
      (uint8_t)(route->destination | (route->source << 3) | ((route->last_packet ? 1u : 0u) << 6));
  out[1] = (uint8_t)(route->function | (route->version << 6));
  return SCOUT_OK;
}

scout_status_t link_route_unpack(const uint8_t in[2], link_route_t *route) {
  if (in == NULL || route == NULL) {
    return SCOUT_ERR_ARG;
  }
  if ((in[0] & 0x80u) != 0u) {
    return SCOUT_ERR_FORMAT;
  }
  route->destination = (uint8_t)(in[0] & 0x07u);
  route->source = (uint8_t)((in[0] >> 3) & 0x07u);
  route->last_packet = (in[0] & 0x40u) != 0u;
  route->function = (uint8_t)(in[1] & 0x3Fu);
  route->version = (uint8_t)(in[1] >> 6);
  return SCOUT_OK;
}

scout_status_t link_frame_encode(const link_packet_t *pkt, uint8_t *out, size_t cap,
                                 size_t *written) {
  if (pkt == NULL || out == NULL || written == NULL) {
    return SCOUT_ERR_ARG;
  }
  *written = 0;
  if (pkt->length > LINK_MAX_DATA) {
    return SCOUT_ERR_RANGE;
  }
  const size_t total = (size_t)pkt->length + LINK_HEADER_SIZE + 3u;
  if (cap < total) {
    return SCOUT_ERR_NOSPACE;
  }
  uint8_t header[2];
  const scout_status_t st = link_route_pack(&pkt->route, header);
  if (st != SCOUT_OK) {
    return st;
  }
  out[0] = (uint8_t)LINK_START_BYTE;
  out[1] = (uint8_t)(pkt->length + LINK_HEADER_SIZE);
  out[2] = header[0];
  out[3] = header[1];
  for (size_t i = 0; i < pkt->length; ++i) {
    out[4 + i] = pkt->data[i];
  }
  uint8_t x = 0;
  for (size_t i = 0; i + 1u < total; ++i) {
    x ^= out[i];
  }
  out[total - 1u] = x;
  *written = total;
  return SCOUT_OK;
}

void link_decoder_init(link_decoder_t *dec) {
  if (dec == NULL) {
    return;
  }
  dec->state = LINK_DEC_WAIT_START;
  dec->length = 0;
  dec->index = 0;
  dec->checksum = 0;
  for (size_t i = 0; i < LINK_MTU; ++i) {
    dec->payload[i] = 0;
  }
  dec->stats.frames_ok = 0;
  dec->stats.garbage_bytes = 0;
  dec->stats.bad_length = 0;
  dec->stats.bad_checksum = 0;
  dec->stats.bad_header = 0;
  dec->stats.flow_control = 0;
}

// One handler per decoder state: each takes the next byte and says what the byte completed.

static scout_status_t link_dec_wait_start(link_decoder_t *dec, uint8_t byte) {
  if (byte == LINK_START_BYTE) {
    dec->checksum = byte;
    dec->state = LINK_DEC_LENGTH;
  } else {
    dec->stats.garbage_bytes++;
  }
  return SCOUT_ERR_EMPTY;
}

static scout_status_t link_dec_length(link_decoder_t *dec, uint8_t byte) {
  if (byte == LINK_START_BYTE) {
    // 0xFF can never be a length: the previous start byte was noise, this one may be real.
    dec->stats.garbage_bytes++;
    dec->checksum = byte;
    return SCOUT_ERR_EMPTY;
  }
  if (byte == 0u) {
    dec->stats.flow_control++;
    dec->state = LINK_DEC_WAIT_START;
    return SCOUT_ERR_EMPTY;
  }
  if (byte < LINK_HEADER_SIZE || byte > LINK_MTU) {
    dec->stats.bad_length++;
    dec->state = LINK_DEC_WAIT_START;
    return SCOUT_ERR_FORMAT;
  }
  dec->length = byte;
  dec->index = 0;
  dec->checksum ^= byte;
  dec->state = LINK_DEC_PAYLOAD;
  return SCOUT_ERR_EMPTY;
}

static scout_status_t link_dec_payload(link_decoder_t *dec, uint8_t byte) {
  // The length check keeps index < length <= LINK_MTU; this guard keeps a corrupted decoder
  // struct in bounds too.
  if (dec->index >= LINK_MTU || dec->length > LINK_MTU || dec->index >= dec->length) {
    dec->state = LINK_DEC_WAIT_START;
    dec->stats.bad_length++;
    return SCOUT_ERR_FORMAT;
  }
  dec->payload[dec->index++] = byte;
  dec->checksum ^= byte;
  if (dec->index == dec->length) {
    dec->state = LINK_DEC_CHECKSUM;
  }
  return SCOUT_ERR_EMPTY;
}

static scout_status_t link_dec_checksum(link_decoder_t *dec, uint8_t byte, link_packet_t *pkt) {
  dec->state = LINK_DEC_WAIT_START;
  if (byte != dec->checksum) {
    dec->stats.bad_checksum++;
    return SCOUT_ERR_CHECKSUM;
  }
  if (dec->length < LINK_HEADER_SIZE || dec->length > LINK_MTU) {
    dec->stats.bad_length++;
    return SCOUT_ERR_FORMAT;
  }
  link_route_t route;
  if (link_route_unpack(dec->payload, &route) != SCOUT_OK) {
    dec->stats.bad_header++;
    return SCOUT_ERR_FORMAT;
  }
  pkt->route = route;
  pkt->length = (uint8_t)(dec->length - LINK_HEADER_SIZE);
  for (size_t i = 0; i < pkt->length; ++i) {
    pkt->data[i] = dec->payload[LINK_HEADER_SIZE + i];
  }
  dec->stats.frames_ok++;
  return SCOUT_OK;
}

scout_status_t link_decoder_feed(link_decoder_t *dec, uint8_t byte, link_packet_t *pkt) {
  if (dec == NULL || pkt == NULL) {
    return SCOUT_ERR_ARG;
  }
  switch (dec->state) {
    case LINK_DEC_WAIT_START:
      return link_dec_wait_start(dec, byte);
    case LINK_DEC_LENGTH:
      return link_dec_length(dec, byte);
    case LINK_DEC_PAYLOAD:
      return link_dec_payload(dec, byte);
    case LINK_DEC_CHECKSUM:
      return link_dec_checksum(dec, byte, pkt);
  }
  // An out-of-range state (corrupted struct) restarts the search.
  dec->state = LINK_DEC_WAIT_START;
  return SCOUT_ERR_STATE;
}

static void link_app_route(link_packet_t *pkt, uint8_t source, uint8_t destination) {
  pkt->route.destination = destination;
  pkt->route.source = source;
  pkt->route.last_packet = true;
  pkt->route.function = LINK_FUNC_APP;
  pkt->route.version = 0;
}

// Common checks of an incoming application packet of type `type` and exact data size `size`.
static scout_status_t link_app_check(const link_packet_t *pkt, uint8_t type) {
  if (pkt->length > LINK_MAX_DATA) {
    return SCOUT_ERR_FORMAT;
  }
  if (pkt->route.function != LINK_FUNC_APP) {
    return SCOUT_ERR_FORMAT;
  }
  if (pkt->route.version != 0u) {
    return SCOUT_ERR_VERSION;
  }
  if (pkt->length < 1u || pkt->data[0] != type) {
    return SCOUT_ERR_FORMAT;
  }
  return SCOUT_OK;
}

static bool link_box_valid(const link_box_t *b) {
  return b->class_id >= 1u && b->class_id <= LINK_MAX_CLASS && b->xmax <= LINK_MAX_COORD &&
         b->ymax <= LINK_MAX_COORD && b->xmin <= b->xmax && b->ymin <= b->ymax;
}

scout_status_t link_detections_encode(const link_detections_t *msg, link_packet_t *pkt) {
  if (msg == NULL || pkt == NULL) {
    return SCOUT_ERR_ARG;
  }
  if (msg->count > LINK_MAX_BOXES) {
    return SCOUT_ERR_RANGE;
  }
  for (size_t i = 0; i < msg->count; ++i) {
    if (!link_box_valid(&msg->boxes[i])) {
      return SCOUT_ERR_RANGE;
    }
  }
  link_app_route(pkt, LINK_TARGET_GAP8, LINK_TARGET_STM32);
  uint8_t *d = pkt->data;
  d[0] = LINK_MSG_DETECTIONS;
  link_put_u32(&d[1], msg->frame_id);
  link_put_u32(&d[5], msg->timestamp_ms);
  d[9] = msg->count;
  for (size_t i = 0; i < msg->count; ++i) {
    const link_box_t *b = &msg->boxes[i];
    uint8_t *p = &d[10 + 8 * i];
    p[0] = b->class_id;
    p[1] = b->score;
    link_put_pair12(&p[2], b->xmin, b->ymin);
    link_put_pair12(&p[5], b->xmax, b->ymax);
  }
  pkt->length = (uint8_t)LINK_DETECTIONS_SIZE(msg->count);
  return SCOUT_OK;
}

scout_status_t link_detections_decode(const link_packet_t *pkt, link_detections_t *msg) {
  if (pkt == NULL || msg == NULL) {
    return SCOUT_ERR_ARG;
  }
  scout_status_t st = link_app_check(pkt, LINK_MSG_DETECTIONS);
  if (st != SCOUT_OK) {
    return st;
  }
  if (pkt->length < LINK_DETECTIONS_SIZE(0u)) {
    return SCOUT_ERR_FORMAT;
  }
  const uint8_t *d = pkt->data;
  link_detections_t m;
  m.frame_id = link_get_u32(&d[1]);
  m.timestamp_ms = link_get_u32(&d[5]);
  m.count = d[9];
  if (m.count > LINK_MAX_BOXES) {
    return SCOUT_ERR_RANGE;
  }
  if (pkt->length != LINK_DETECTIONS_SIZE(m.count)) {
    return SCOUT_ERR_FORMAT;
  }
  for (size_t i = 0; i < LINK_MAX_BOXES; ++i) {
    link_box_t *b = &m.boxes[i];
    if (i >= m.count) {
      b->class_id = 0;
      b->score = 0;
      b->xmin = b->ymin = b->xmax = b->ymax = 0;
      continue;
    }
    const uint8_t *p = &d[10 + 8 * i];
    b->class_id = p[0];
    b->score = p[1];
    link_get_pair12(&p[2], &b->xmin, &b->ymin);
    link_get_pair12(&p[5], &b->xmax, &b->ymax);
    if (!link_box_valid(b)) {
      return SCOUT_ERR_RANGE;
    }
  }
  *msg = m;
  return SCOUT_OK;
}

static bool link_status_valid(const link_status_t *s) {
  return s->model_id < LINK_MODEL_COUNT && s->state <= LINK_DETECTOR_ERROR;
}

scout_status_t link_status_encode(const link_status_t *msg, link_packet_t *pkt) {
  if (msg == NULL || pkt == NULL) {
    return SCOUT_ERR_ARG;
  }
  if (!link_status_valid(msg)) {
    return SCOUT_ERR_RANGE;
  }
  link_app_route(pkt, LINK_TARGET_GAP8, LINK_TARGET_STM32);
  uint8_t *d = pkt->data;
  d[0] = LINK_MSG_STATUS;
  d[1] = msg->model_id;
  d[2] = msg->state;
  d[3] = msg->score_threshold;
  link_put_u32(&d[4], msg->frames);
  link_put_u16(&d[8], msg->fps_x100);
  link_put_u32(&d[10], msg->uptime_ms);
  link_put_u16(&d[14], msg->camera_errors);
  link_put_u16(&d[16], msg->inference_errors);
  link_put_u16(&d[18], msg->link_errors);
  pkt->length = LINK_STATUS_SIZE;
  return SCOUT_OK;
}

scout_status_t link_status_decode(const link_packet_t *pkt, link_status_t *msg) {
  if (pkt == NULL || msg == NULL) {
    return SCOUT_ERR_ARG;
  }
  scout_status_t st = link_app_check(pkt, LINK_MSG_STATUS);
  if (st != SCOUT_OK) {
    return st;
  }
  if (pkt->length != LINK_STATUS_SIZE) {
    return SCOUT_ERR_FORMAT;
  }
  const uint8_t *d = pkt->data;
  link_status_t m;
  m.model_id = d[1];
  m.state = d[2];
  m.score_threshold = d[3];
  m.frames = link_get_u32(&d[4]);
  m.fps_x100 = link_get_u16(&d[8]);
  m.uptime_ms = link_get_u32(&d[10]);
  m.camera_errors = link_get_u16(&d[14]);
  m.inference_errors = link_get_u16(&d[16]);
  m.link_errors = link_get_u16(&d[18]);
  if (!link_status_valid(&m)) {
    return SCOUT_ERR_RANGE;
  }
  *msg = m;
  return SCOUT_OK;
}

static bool link_command_valid(const link_command_t *c) {
  switch (c->command) {
    case LINK_CMD_START:
    case LINK_CMD_STOP:
      return c->arg == 0u;
    case LINK_CMD_SELECT_MODEL:
      return c->arg < LINK_MODEL_COUNT;
    case LINK_CMD_SET_THRESHOLD:
      return true;
    default:
      return false;
  }
}

scout_status_t link_command_encode(const link_command_t *msg, link_packet_t *pkt) {
  if (msg == NULL || pkt == NULL) {
    return SCOUT_ERR_ARG;
  }
  if (!link_command_valid(msg)) {
    return SCOUT_ERR_RANGE;
  }
  link_app_route(pkt, LINK_TARGET_STM32, LINK_TARGET_GAP8);
  pkt->data[0] = LINK_MSG_COMMAND;
  pkt->data[1] = msg->command;
  pkt->data[2] = msg->arg;
  pkt->length = LINK_COMMAND_SIZE;
  return SCOUT_OK;
}

scout_status_t link_command_decode(const link_packet_t *pkt, link_command_t *msg) {
  if (pkt == NULL || msg == NULL) {
    return SCOUT_ERR_ARG;
  }
  scout_status_t st = link_app_check(pkt, LINK_MSG_COMMAND);
  if (st != SCOUT_OK) {
    return st;
  }
  if (pkt->length != LINK_COMMAND_SIZE) {
    return SCOUT_ERR_FORMAT;
  }
  link_command_t m;
  m.command = pkt->data[1];
  m.arg = pkt->data[2];
  if (!link_command_valid(&m)) {
    return SCOUT_ERR_RANGE;
  }
  *msg = m;
  return SCOUT_OK;
}
