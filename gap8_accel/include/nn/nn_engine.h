/// @file nn_engine.h
/// Runs a loaded model layer by layer on an arena planned ahead (no heap): the caller provides
/// nn_engine_arena_size() bytes, and every activation lives at its planned offset there.
///
/// Two execution paths give the same bytes:
/// - reference: each layer on whole tensors; on one core, or split over the cores of the open
///   cluster (output rows, channels or elements per core) when nn_cluster_open was called;
/// - tiled: each layer split into the planned L1 tiles, moved by DMA between the arena (L2/L3)
///   and the cluster's L1, double-buffered, every tile shared by the cluster's cores
///   (nn_cluster.h; 8 threads on the host, 8 cores on the GAP8).
///   Its convolutions run the portable range kernels of the reference dispatch table: the tiles
///   carry the model's own weights, one channel chunk at a time, into L1, and the fast tables'
///   packed layouts cover whole layers; ADD runs on the selected table.
#ifndef NN_ENGINE_H
#define NN_ENGINE_H

#include <stddef.h>
#include <stdint.h>

#include "nn/nn_dispatch.h"
#include "nn/nn_model.h"
#include "nn/nn_plan.h"
#include "nn/nn_ssd.h"
#include "scout/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Kernel selection, per engine (the values of nn_dispatch_select in nn_dispatch.h). Both give
/// the same bytes.
typedef enum nn_engine_kernels {
  /// the portable reference kernels only (nn_dispatch_ref), CONV_2D also for 1x1 layers
  NN_KERNELS_REF = NN_DISPATCH_REF,
  /// the 1x1 kernel for 1x1 layers and the fastest dispatch table of this CPU (weights re-laid
  /// out once at init) on the reference path; the tiled path runs its convolutions on the
  /// reference table's range kernels (see nn_engine.h's header) and ADD on the fast table
  NN_KERNELS_AUTO = NN_DISPATCH_AUTO,
} nn_engine_kernels_t;

/// Execution path.
typedef enum nn_engine_path {
  NN_PATH_REFERENCE = 0,  ///< whole tensors, one core
  NN_PATH_TILED = 1,      ///< planned L1 tiles on the open cluster (nn_cluster_open first)
} nn_engine_path_t;

/// Options; start from nn_engine_options_default().
typedef struct nn_engine_options {
  nn_engine_kernels_t kernels;  ///< NN_KERNELS_AUTO
  nn_engine_path_t path;        ///< NN_PATH_REFERENCE
  /// 1: the input holds one grayscale frame [1, H, W, 1] instead of its copies in the model's C
  /// channels, and the first CONV_2D runs on channel-summed weights (nn_conv_gray.h; the same
  /// bytes). Needs nn_engine_gray_supported() and the reference path. 0 (default): C channels.
  int gray_input;
  /// 1 (default): on the reference path, a 1x1 CONV_2D whose only reader is the ADD right after
  /// it runs together with that ADD, a few output rows at a time (the rows are added while they
  /// are in the cache); the same kernels on the same rows, so the same bytes. 0: layer by layer.
  /// The tiled path ignores it.
  int fuse;
  /// Reference path on an open cluster of several cores: a layer with less work than this
  /// (multiply-accumulates plus output bytes) runs on core 0 alone, a larger one is shared by
  /// the cores (bands of output rows or channels, the same bytes). Default
  /// NN_ENGINE_PARALLEL_MIN_WORK; 0 shares every layer the cores can split.
  uint32_t parallel_min_work;
} nn_engine_options_t;

/// Default nn_engine_options_t.parallel_min_work: below this a fork and join of the host's
/// threads costs more than the second core saves.
#define NN_ENGINE_PARALLEL_MIN_WORK 131072u

/// nn_engine_layer_fusion values.
enum {
  NN_FUSE_NONE = 0,  ///< the layer runs alone
  NN_FUSE_HEAD = 1,  ///< a 1x1 CONV_2D that also computes the ADD after it
  NN_FUSE_TAIL = 2,  ///< that ADD: computed by the layer before, its run only reports it
};

/// Called after each layer with its index and output (for dumps and profiles).
typedef void (*nn_engine_layer_cb_t)(void *user, uint32_t layer, const int8_t *output,
                                     uint32_t bytes);

/// Engine state (views into the model, the plan and the arena).
typedef struct nn_engine {
  const nn_model_t *model;
  const nn_plan_t *plan;
  nn_engine_options_t options;
  uint8_t *arena;
  size_t arena_size;
  uint8_t *region[3];              ///< activation region bases by nn_plan_region_t (L2, L3)
  nn_ssd_t *ssd;                   ///< post-processing tables (in the arena)
  const nn_ssd_anchor_t *anchors;  ///< embedded in the model or generated into the arena
  uint8_t *scratch;                ///< kernel / post-processing scratch (in the arena)
  size_t scratch_size;
  const nn_dispatch_t *dispatch;  ///< kernel table of the reference path (nn_dispatch.h)
  const int8_t **layer_weights;   ///< per layer: weights re-laid out for `dispatch`, or NULL
  int32_t gray_layer;             ///< layer run on the grayscale kernel, -1 for none
  int16_t *gray_weights;          ///< its channel-summed weights (in the arena)
  uint8_t fusion[NN_MAX_LAYERS];  ///< per layer: NN_FUSE_NONE, NN_FUSE_HEAD or NN_FUSE_TAIL
  nn_engine_layer_cb_t cb;
  void *cb_user;
} nn_engine_t;

/// Default options (auto kernels, reference path, fusion on, C-channel input).
nn_engine_options_t nn_engine_options_default(void);

/// Bytes of arena nn_engine_init needs for `model` planned as `plan` (activations, anchors,
/// post-processing tables, scratch, and the weights the fastest kernel table of this CPU
/// re-lays out once at init), 0 on a bad argument. Enough for either kernel selection.
size_t nn_engine_arena_size(const nn_model_t *model, const nn_plan_t *plan);

/// Prepares an engine: validates every layer with its kernel's prepare function, places the
/// regions in `arena` (16-byte aligned, at least nn_engine_arena_size bytes), builds the
/// post-processing tables and anchors. The model and plan must outlive the engine.
/// @return SCOUT_OK, SCOUT_ERR_ARG (with a message naming the layer), SCOUT_ERR_NOSPACE
scout_status_t nn_engine_init(nn_engine_t *engine, const nn_model_t *model, const nn_plan_t *plan,
                              const nn_engine_options_t *options, void *arena, size_t arena_size,
                              char *msg, size_t msg_size);

/// 1 when the model's input [1, H, W, C] (C in 2..258) feeds exactly one layer and that layer
/// is a CONV_2D, so that options.gray_input can take a grayscale frame directly; else 0.
int nn_engine_gray_supported(const nn_model_t *model);

/// Channels the caller writes per input pixel: 1 with options.gray_input, else the model's C.
int32_t nn_engine_input_channels(const nn_engine_t *engine);

/// Pointer to the storage of activation `id` in the arena (valid while that tensor is live:
/// the input before nn_engine_run, the two outputs after it), NULL for constants.
int8_t *nn_engine_tensor(const nn_engine_t *engine, uint16_t id);

/// The model's int8 input tensor [1, H, W, C] (C = nn_engine_input_channels), to fill before
/// nn_engine_run.
int8_t *nn_engine_input(const nn_engine_t *engine);

/// Installs (or clears, cb = NULL) the per-layer callback.
void nn_engine_set_callback(nn_engine_t *engine, nn_engine_layer_cb_t cb, void *user);

/// Runs every layer on the input. @return SCOUT_OK or the first kernel error.
scout_status_t nn_engine_run(nn_engine_t *engine);

/// How layer `li` runs (NN_FUSE_*; NN_FUSE_NONE for a bad argument).
int nn_engine_layer_fusion(const nn_engine_t *engine, uint32_t li);

/// Runs layer `li` only (the inputs must be in place): for profiling. A NN_FUSE_HEAD layer also
/// computes the ADD after it; running that NN_FUSE_TAIL ADD then only calls the callback.
scout_status_t nn_engine_run_layer(nn_engine_t *engine, uint32_t li);

/// SSD post-processing of the current outputs into at most `capacity` detections, best first.
scout_status_t nn_engine_detect(nn_engine_t *engine, nn_ssd_detection_t *detections,
                                int32_t capacity, int32_t *count);

#ifdef __cplusplus
}
#endif
#endif
