/// @file detection.hpp
/// Detections in camera-frame pixels, how a mission scores them against the renderer's ground
/// truth, and the oracle detector, a fast stand-in for the CNN.
///
/// Scoring (issue "closed loop", the paper's Sec. IV-C): an object is found when a detection
/// with score >= the threshold (default 0.3, the paper's viewer) matches its ground-truth box
/// with IoU >= 0.5 in some frame. Per frame, detections are matched greedily in decreasing
/// score to the unmatched ground-truth box of the same class with the highest IoU (the COCO
/// rule); a detection over the threshold that matches nothing is a false positive.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "scout/link.h"
#include "sim/frame_render.hpp"

namespace sim {

/// One detection, box in frame pixels [x, y, w, h] (COCO: top-left corner).
struct Detection {
  int class_id = 0;  ///< 1 = bottle, 2 = tin can (link_box_t)
  float score = 0;   ///< 0..1
  std::array<float, 4> bbox{};
};

/// Class name ("bottle", "tin_can") <-> link class id (1, 2); 0 when unknown.
int detection_class_id(const std::string &cls);
const char *detection_class_name(int class_id);

/// Intersection over union of two [x, y, w, h] boxes (0 when either is empty).
float box_iou(const std::array<float, 4> &a, const std::array<float, 4> &b);

/// link_detections_t (what crossed the link) -> detections (score / 255, box [x, y, w, h]).
std::vector<Detection> detections_from_link(const link_detections_t &msg);

/// The mission's detection record.
class DetectionScorer {
 public:
  /// `objects`: the room's object count; score_threshold and iou_threshold as above.
  explicit DetectionScorer(size_t objects, float score_threshold = 0.3f,
                           float iou_threshold = 0.5f);
  /// Scores one processed frame captured at t_s; returns, per truth box, whether a detection
  /// matched it.
  std::vector<char> add_frame(double t_s, const std::vector<GtBox> &truth,
                              const std::vector<Detection> &det);
  int frames() const { return frames_; }
  int objects_found() const;
  int false_positives() const { return false_positives_; }
  /// Per room object: time of the first frame that found it, s; negative = never.
  const std::vector<double> &first_detection_s() const { return first_; }

 private:
  float score_thr_, iou_thr_;
  int frames_ = 0;
  int false_positives_ = 0;
  std::vector<double> first_;
};

/// Oracle detector: detects each visible object with a probability that falls with distance and
/// blur and rises with the object's apparent size, at the CNN's frame rate, with box jitter and
/// a rate of false positives. The probability is a logistic in
///   z = bias + size_gain * ln(visible box height, px) + dist_gain * distance_m
///       + blur_gain * blur_px + visible_gain * visible fraction,
/// the model that tools/sim/fit_oracle.py fits to measured CNN results on rendered frames.
/// Defaults: a prior, written before any model was trained (the CLI's --detector oracle loads
/// the fit to the shipped width-1.0 model instead, models/oracle_ssd_100.json, docs/sim.md):
/// an SSD on a 320x240 frame, whose smallest anchors are 24 px (scale 0.1 of 240), finds an
/// unblurred, fully visible bottle 1.8 m away (24 px tall) with probability 0.4 per frame, at
/// 1.1 m (40 px) with 0.8 and at 3.7 m (12 px) with 0.03; half occluded divides the odds by e.
/// tools/sim/fit_oracle.py refits it to a model's closed-loop flights (docs/detector.md).
struct OracleParams {
  float bias = -11.0f;                      ///< logistic intercept
  float size_gain = 3.0f;                   ///< per ln(px) of the visible box height
  float dist_gain = -0.5f;                  ///< per metre of horizontal distance
  float blur_gain = -0.15f;                 ///< per pixel of motion blur over the exposure
  float visible_gain = 2.0f;                ///< per unit of visible fraction
  float min_height_px = 6;                  ///< smaller boxes are never detected
  float box_jitter = 0.06f;                 ///< box edge noise, fraction of the box size (sigma)
  float fp_per_frame = 0.02f;               ///< expected false positives per frame
  float score_lo = 0.3f, score_hi = 0.95f;  ///< detection scores, mapped from the probability
};

/// Reads oracle parameters written by tools/sim/fit_oracle.py (JSON object; fields missing
/// from it keep their defaults). Throws std::runtime_error naming the file and the field.
OracleParams oracle_params_load(const std::string &path);

class OracleDetector {
 public:
  OracleDetector(const OracleParams &p, uint32_t seed, int width = 320, int height = 240);
  /// Detection probability of one ground-truth box at the given motion blur (pixels).
  float probability(const GtBox &box, float blur_px) const;
  /// Detections of frame `frame_index` (deterministic for seed + frame index).
  std::vector<Detection> detect(const std::vector<GtBox> &truth, float blur_px,
                                uint64_t frame_index) const;
  const OracleParams &params() const { return p_; }

 private:
  OracleParams p_;
  uint32_t seed_;
  int w_, h_;
};

/// Image motion over the exposure, pixels: translation of a point at `distance_m` plus the
/// yaw sweep (fx * yaw rate * exposure).
float motion_blur_px(float speed_mps, float yaw_rate_dps, float exposure_ms, float fx_px,
                     float distance_m);

}  // namespace sim
