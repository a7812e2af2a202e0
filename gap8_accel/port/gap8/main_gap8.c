// GAP8 application: the flashed model image (tools/nn/model_to_c.py -> model_data.c) runs as
// the portable detector application (nn_detector.h): capture a frame from the HM01B0 into L2,
// run it (the tiled engine as a cluster task on the 8 cores), send the link bytes to the STM32
// over CPX; STM32 commands arrive on a CPX receive task. Built with the GAP SDK and Bitcraze's
// CPX library (README.md); not compiled in this repository's presets.
#include "pmsis.h"

#include <string.h>

#include "bsp/camera/himax.h"
#include "cpx.h"
#include "model_data.h"
#include "nn/nn_cluster.h"
#include "nn/nn_detector.h"
#include "nn/nn_engine.h"

#define ARENA_BYTES (200u * 1024u)
// The HM01B0 QVGA frame as the driver delivers it (rows of 320 + 4), cropped to 320x240.
#define CAM_W 324u
#define CAM_H 244u
#define COMMAND_QUEUE 4

struct pi_device *nn_gap8_cluster_device(void);

static nn_model_t model;
static nn_plan_t plan;
static nn_engine_t engine;
static nn_detector_t detector;
static PI_L2 _Alignas(16) uint8_t arena[ARENA_BYTES];
static PI_L2 uint8_t frame[CAM_W * CAM_H];
static uint8_t out[NN_DETECTOR_OUT_MAX];
static struct pi_device camera;
static QueueHandle_t commands;
static scout_status_t run_status;

static void cluster_entry(void *arg) {
  run_status = nn_engine_run((nn_engine_t *)arg);
}

// nn_detector's inference seam: team forks and cluster DMA are cluster-side calls.
static scout_status_t run_on_cluster(nn_engine_t *e, void *user) {
  (void)user;
  struct pi_cluster_task task;
  pi_cluster_task(&task, cluster_entry, e);
  pi_cluster_send_task_to_cl(nn_gap8_cluster_device(), &task);
  return run_status;
}

static int open_camera(void) {
  struct pi_himax_conf conf;
  pi_himax_conf_init(&conf);
  conf.format = PI_CAMERA_QVGA;
  pi_open_from_conf(&camera, &conf);
  return pi_camera_open(&camera);
}

// One frame into `frame`, cropped in place to the 320x240 the models take (rows 2..241,
// columns 2..321); returns the capture time in ms.
static uint32_t capture(void) {
  pi_camera_control(&camera, PI_CAMERA_CMD_START, 0);
  pi_camera_capture(&camera, frame, sizeof(frame));
  pi_camera_control(&camera, PI_CAMERA_CMD_STOP, 0);
  uint32_t t_ms = pi_time_get_us() / 1000u;
  for (uint32_t y = 0; y < NN_DETECTOR_CAMERA_H; ++y) {
    memmove(&frame[y * NN_DETECTOR_CAMERA_W], &frame[(y + 2u) * CAM_W + 2u], NN_DETECTOR_CAMERA_W);
  }
  return t_ms;
}

// nn_detector writes UART frames (what crosses the ESP32 -> STM32 UART); the GAP8 gives CPX
// packets to the ESP32 over SPI, which frames them again: unwrap ours with the same decoder.
static void send_bytes(const uint8_t *bytes, size_t n) {
  static CPXPacket_t tx;
  link_decoder_t dec;
  link_decoder_init(&dec);
  for (size_t i = 0; i < n; ++i) {
    link_packet_t pkt;
    if (link_decoder_feed(&dec, bytes[i], &pkt) != SCOUT_OK) {
      continue;
    }
    cpxInitRoute(CPX_T_GAP8, CPX_T_STM32, CPX_F_APP, &tx.route);
    tx.route.lastPacket = pkt.route.last_packet;
    memcpy(tx.data, pkt.data, pkt.length);
    tx.dataLength = pkt.length;
    cpxSendPacketBlocking(&tx);
  }
}

// STM32 -> GAP8 commands: received on their own task, applied by the main loop between frames
// (the detector is not shared between tasks).
static void command_task(void *arg) {
  (void)arg;
  static CPXPacket_t rx;
  for (;;) {
    cpxReceivePacketBlocking(CPX_F_APP, &rx);
    link_packet_t pkt;
    memset(&pkt, 0, sizeof(pkt));
    pkt.route.destination = (uint8_t)rx.route.destination;
    pkt.route.source = (uint8_t)rx.route.source;
    pkt.route.last_packet = rx.route.lastPacket;
    pkt.route.function = (uint8_t)rx.route.function;
    pkt.length = (uint8_t)(rx.dataLength < LINK_MAX_DATA ? rx.dataLength : LINK_MAX_DATA);
    memcpy(pkt.data, rx.data, pkt.length);
    xQueueSend(commands, &pkt, 0);  // a full queue drops the command; the STM32 repeats it
  }
}

static scout_status_t setup(char *msg, size_t msg_size) {
  scout_status_t st = nn_model_load(&model, scout_model, scout_model_size, msg, msg_size);
  if (st == SCOUT_OK) {
    st = nn_plan_make(&plan, &model, 0, 0, msg, msg_size);
  }
  if (st == SCOUT_OK && plan.l3_peak_bytes != 0) {
    strncpy(msg, "the model needs L3 activations: this port keeps them in L2 only", msg_size);
    return SCOUT_ERR_UNSUPPORTED;
  }
  nn_engine_options_t opt = nn_engine_options_default();
  opt.path = NN_PATH_TILED;
  if (st == SCOUT_OK) {
    st = nn_engine_init(&engine, &model, &plan, &opt, arena, sizeof(arena), msg, msg_size);
  }
  nn_detector_config_t cfg = nn_detector_config_default();
  cfg.run = run_on_cluster;
  nn_engine_t *engines[LINK_MODEL_COUNT] = {&engine, NULL, NULL};
  if (st == SCOUT_OK) {
    st = nn_detector_init(&detector, &cfg, engines, msg, msg_size);
  }
  return st;
}

static void fail(const char *what) {
  cpxPrintToConsole(LOG_TO_CRTP, "scout-gap8: %s\n", what);
  pmsis_exit(-1);
}

static void app(void) {
  char msg[128] = "";
  cpxInit();
  cpxEnableFunction(CPX_F_APP);
  if (setup(msg, sizeof(msg)) != SCOUT_OK) {
    fail(msg);
  }
  if (nn_cluster_open(8) != SCOUT_OK) {
    fail("cannot open the cluster");
  }
  if (open_camera() != 0) {
    fail("cannot open the HM01B0 camera");
  }
  commands = xQueueCreate(COMMAND_QUEUE, sizeof(link_packet_t));
  xTaskCreate(command_task, "scout_cmd", configMINIMAL_STACK_SIZE * 2, NULL, tskIDLE_PRIORITY + 1,
              NULL);
  for (;;) {
    link_packet_t pkt;
    while (xQueueReceive(commands, &pkt, 0) == pdTRUE) {
      nn_detector_command(&detector, &pkt);
    }
    size_t n = 0;
    if (detector.state == LINK_DETECTOR_RUNNING) {
      uint32_t t_ms = capture();
      nn_detector_process(&detector, frame, NN_DETECTOR_CAMERA_W, NN_DETECTOR_CAMERA_H, t_ms, out,
                          sizeof(out), &n);
    } else {
      vTaskDelay(10);  // stopped: heartbeats only
      nn_detector_tick(&detector, pi_time_get_us() / 1000u, out, sizeof(out), &n);
    }
    send_bytes(out, n);
  }
}

int main(void) {
  return pmsis_kickoff((void *)app);
}
