/// @file nn_detector.h
/// The GAP8 application logic, portable: one camera frame in, the UART bytes of the GAP8 ->
/// STM32 link out. nn_detector_process checks the frame against the model input, converts the
/// pixels as `scout-nn run` does (nn_frame.h), runs the engine, post-processes
/// (nn_engine_detect), keeps the boxes scored at or above the threshold and encodes them as one
/// detections message (link.h, CPX route GAP8 -> STM32, function APP) in one UART frame,
/// followed by a status heartbeat when one is due. STM32 -> GAP8 commands (start, stop, select
/// model, set threshold) arrive as packets (nn_detector_command) or as raw UART bytes
/// (nn_detector_receive). The same code runs in the PMSIS application (port/gap8/main_gap8.c)
/// and in the simulator's GAP8 node (sim_host/src/gap8_node.cpp).
///
/// Detections -> link boxes (docs/detector.md, "GAP8 application"):
/// - class_id (0-based, background excluded) -> class_id + 1 (1 bottle, 2 tin can);
/// - score_q16 (0..65536) -> score = (score_q16 * 255 + 32768) >> 16, 0..255 (round half up);
/// - box_px (ymin, xmin, ymax, xmax, not clipped) -> xmin, ymin, xmax, ymax clipped to
///   [0, W] x [0, H] of the frame.
/// C11, no heap, no floating point, no libc beyond <string.h>.
#ifndef NN_DETECTOR_H
#define NN_DETECTOR_H

#include <stddef.h>
#include <stdint.h>

#include "nn/nn_engine.h"
#include "scout/link.h"
#include "scout/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// AI-deck camera frame (HM01B0 QVGA cropped as the release does), pixels.
#define NN_DETECTOR_CAMERA_W 320
#define NN_DETECTOR_CAMERA_H 240
/// Bytes nn_detector_process / nn_detector_tick may write: a detections frame and a status frame.
#define NN_DETECTOR_OUT_MAX (2u * LINK_FRAME_MAX)
/// Default score threshold: 77/255 = 0.302, the release viewer's "score >= 0.3".
#define NN_DETECTOR_DEFAULT_THRESHOLD 77u

/// Configuration; start from nn_detector_config_default().
typedef struct nn_detector_config {
  int32_t camera_w;              ///< frame columns the camera delivers, 1..LINK_MAX_COORD (320)
  int32_t camera_h;              ///< frame rows, 1..LINK_MAX_COORD (240)
  uint8_t model_id;              ///< model run first, 0..LINK_MODEL_COUNT-1 (0)
  uint8_t score_threshold;       ///< boxes with a link score below it are not sent (77)
  uint8_t start_running;         ///< 1: process frames from init (1); 0: wait for START
  uint32_t status_every_frames;  ///< heartbeat every this many frames, 0 = not by count (0)
  uint32_t status_every_ms;      ///< heartbeat when this many ms passed since the last (1000)
  /// Runs one inference of `engine` (NULL, the default: nn_engine_run on the calling core). The
  /// GAP8 port sends nn_engine_run to the cluster as a task here (team forks and cluster DMA
  /// are cluster-side calls); the host opens its thread cluster around the call.
  scout_status_t (*run)(nn_engine_t *engine, void *user);
  void *run_user;  ///< passed to run
} nn_detector_config_t;

/// Application state (no pointers into it are kept elsewhere; one per GAP8).
typedef struct nn_detector {
  nn_detector_config_t config;
  nn_engine_t *engines[LINK_MODEL_COUNT];  ///< per model id, NULL where none is loaded
  int8_t lut[LINK_MODEL_COUNT][256];       ///< pixel -> int8 input, per model (nn_frame_lut)
  uint8_t model_id;                        ///< the model that runs
  uint8_t state;                           ///< link_detector_state_t
  uint8_t threshold;                       ///< current score threshold, 0..255
  uint8_t status_pending;                  ///< 1: send a heartbeat with the next output
  uint32_t frame_id;                       ///< id of the next frame given to process, from 0
  uint32_t frames;                         ///< frames run through the model since init
  uint32_t now_ms;                         ///< latest GAP8 time seen (capture or tick)
  uint32_t status_ms;                      ///< time of the last heartbeat (init: 0)
  uint32_t status_frames;                  ///< `frames` at the last heartbeat
  uint16_t fps_x100;                       ///< throughput over the last heartbeat window
  uint16_t camera_errors;                  ///< frames rejected (size, NULL)
  uint16_t inference_errors;               ///< engine or post-processing failures
  uint16_t link_errors;                    ///< bad incoming bytes or commands, encoder failures
  link_decoder_t rx;                       ///< STM32 -> GAP8 UART decoder (nn_detector_receive)
  link_detections_t last;                  ///< the detections of the last frame run
  const char *error;                       ///< what the last failing call rejected, or ""
} nn_detector_t;

/// Defaults: 320x240 camera, model 0, threshold 77, running, heartbeat every 1000 ms.
nn_detector_config_t nn_detector_config_default(void);

/// Sets up the application over initialised engines (nn_engine_init; they must outlive it).
/// Every given engine's model must take the camera frame: input [1, camera_h, camera_w, C] of
/// int8, boxes of camera_h x camera_w pixels, at most LINK_MAX_CLASS classes.
/// @param engines  [LINK_MODEL_COUNT] per model id, NULL where none; engines[config->model_id]
///                 must be given
/// @param msg      receives a message naming what is wrong (may be NULL)
/// @return SCOUT_OK, SCOUT_ERR_ARG (bad config, missing engine), SCOUT_ERR_UNSUPPORTED (a
///         model the camera cannot feed or the link cannot carry)
scout_status_t nn_detector_init(nn_detector_t *det, const nn_detector_config_t *config,
                                nn_engine_t *const engines[LINK_MODEL_COUNT], char *msg,
                                size_t msg_size);

/// One camera frame -> link bytes. While running: the frame must be the model's H x W
/// (else camera_errors + 1, SCOUT_ERR_ARG); it is run through the selected model and its
/// detections (those scored >= threshold, best first, at most LINK_MAX_BOXES) are encoded as
/// one UART frame with frame_id and timestamp = capture_ms. Stopped: nothing is run. A due
/// heartbeat (nn_detector_tick) follows in both cases, also after an error.
/// @param gray        [width * height] 8-bit gray, row-major, row 0 at the top
/// @param capture_ms  GAP8 time of the capture, ms (also the heartbeat clock)
/// @param out         [cap] receives the bytes; cap >= NN_DETECTOR_OUT_MAX always suffices
/// @param written     receives the bytes written (0 when there is nothing to send)
/// @return SCOUT_OK, SCOUT_ERR_ARG (NULL, wrong size), SCOUT_ERR_NOSPACE (cap), SCOUT_ERR_STATE
///         (state error: the selected model is not loaded), or the engine's error
scout_status_t nn_detector_process(nn_detector_t *det, const uint8_t *gray, int32_t width,
                                   int32_t height, uint32_t capture_ms, uint8_t *out, size_t cap,
                                   size_t *written);

/// Writes a status heartbeat (one UART frame, 25 bytes) when one is due at `now_ms`: after
/// status_every_frames frames or status_every_ms ms since the last, or after a command.
/// @return SCOUT_OK (written = 0 when none is due), SCOUT_ERR_ARG, SCOUT_ERR_NOSPACE
scout_status_t nn_detector_tick(nn_detector_t *det, uint32_t now_ms, uint8_t *out, size_t cap,
                                size_t *written);

/// Detections (best first, as nn_engine_detect gives them) -> link boxes with the conversion
/// of this header's introduction: those with a link score >= det->threshold, at most
/// LINK_MAX_BOXES, in the same order. Sets msg->count and msg->boxes[0..count) only.
void nn_detector_convert(const nn_detector_t *det, const nn_ssd_detection_t *detections,
                         int32_t count, link_detections_t *msg);

/// The current status (what the next heartbeat carries, fps of the last window).
void nn_detector_status(const nn_detector_t *det, link_status_t *status);

/// Applies one STM32 -> GAP8 packet: START (running, or state error when the selected model is
/// not loaded), STOP, SELECT_MODEL (a loaded model id), SET_THRESHOLD. A heartbeat follows
/// with the next output. A packet that is no valid command, or a model id without an engine,
/// counts as a link error.
/// @return SCOUT_OK, SCOUT_ERR_ARG (NULL), the decoder's error (link_command_decode), or
///         SCOUT_ERR_RANGE (model not loaded)
scout_status_t nn_detector_command(nn_detector_t *det, const link_packet_t *pkt);

/// Feeds raw STM32 -> GAP8 UART bytes to the detector's decoder and applies every complete
/// command; rejected frames and commands count as link errors.
/// @return SCOUT_OK, or the last error seen in these bytes
scout_status_t nn_detector_receive(nn_detector_t *det, const uint8_t *bytes, size_t n);

#ifdef __cplusplus
}
#endif
#endif
