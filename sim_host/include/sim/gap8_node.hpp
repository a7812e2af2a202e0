/// @file gap8_node.hpp
/// The GAP8 as an LCM node: it subscribes to camera frames (kChanFrame, camera_frame_t), runs
/// the portable GAP8 application (gap8_accel nn_detector.h) on each with the host engine and a
/// model file loaded as `scout-nn run` loads it (nn_model_load, nn_plan_make with the GAP8
/// budgets, the same engine options), and publishes the UART bytes it produces (detections,
/// heartbeats) on kChanLink (link_bytes_t) stamped with the capture time plus the GAP8 timing
/// model's latency (gap8_timing.hpp). The simulator's camera asks the node's timing when the
/// next frame is due (timing().next_frame_time).
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "nn/nn_detector.h"
#include "scout_lcm/camera_frame_t.hpp"
#include "scout_lcm/link_bytes_t.hpp"
#include "sim/gap8_timing.hpp"

namespace sim {

/// A model file or a detector setup was refused; what() names the file and the reason.
class Gap8Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Gap8NodeConfig {
  std::string model_path;  ///< scout model (.bin, tools/nn/import_tflite.py)
  /// Link model id the model runs as (0 SSD 1.0, 1 0.75, 2 0.5): the heartbeat reports it and
  /// the default timing is that row of Table II.
  int model_id = 0;
  /// Camera size, threshold, heartbeat; detector.model_id is set from model_id.
  nn_detector_config_t detector = nn_detector_config_default();
  nn_engine_kernels_t kernels = NN_KERNELS_AUTO;  ///< as scout-nn run (same bytes either way)
  bool gray = true;  ///< grayscale first layer where the model allows it (scout-nn default)
  bool fuse = true;  ///< layer fusion (scout-nn default; same bytes either way)
  int threads = 1;   ///< host threads the reference path splits each layer over, 1..8
  Gap8TimingParams timing = gap8_timing_table2(0);  ///< set to the model id's row by default
  bool timing_from_model_id = true;                 ///< true: timing = gap8_timing_table2(model_id)
  std::string link_channel = "SCOUT_LINK";          ///< where the link bytes go (bus.hpp kChanLink)
};

class Gap8Node {
 public:
  /// Loads and plans the model, prepares the engine and the detector and subscribes to
  /// kChanFrame on `lcm` (which must outlive the node). Throws Gap8Error.
  Gap8Node(lcm::LCM &lcm, const Gap8NodeConfig &cfg);
  ~Gap8Node();
  Gap8Node(const Gap8Node &) = delete;
  Gap8Node &operator=(const Gap8Node &) = delete;

  /// Runs one frame through the detector: the link bytes and their arrival time at the STM32
  /// (size 0 when nothing is sent). on_frame publishes this.
  scout_lcm::link_bytes_t process(const scout_lcm::camera_frame_t &frame);

  const Gap8Timing &timing() const { return timing_; }
  const nn_detector_t &detector() const { return det_; }
  const nn_model_t &model() const { return model_; }
  /// Total MACs of one inference of the loaded model (nn_model_layer_macs summed).
  uint64_t model_macs() const;
  int64_t frames() const { return frames_; }         ///< frames received
  uint64_t published() const { return published_; }  ///< link_bytes_t messages sent
  /// What the last frame's processing rejected (empty when it went through).
  const std::string &error() const { return error_; }

 private:
  void on_frame(const void *data, int size);

  struct Buffers;
  lcm::LCM &lcm_;
  Gap8NodeConfig cfg_;
  Gap8Timing timing_;
  std::unique_ptr<Buffers> buf_;
  nn_model_t model_{};
  nn_engine_t engine_{};
  nn_detector_t det_{};
  lcm_subscription_t *sub_ = nullptr;
  int64_t frames_ = 0;
  uint64_t published_ = 0;
  std::string error_;
  std::vector<uint8_t> out_, enc_;
};

}  // namespace sim
