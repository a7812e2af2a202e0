#include "sim/detection.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sim/rng.hpp"

namespace sim {
namespace {

constexpr uint64_t kOracleStream = 0x0bac1e;

float area(const std::array<float, 4> &b) {
  return std::max(0.0f, b[2]) * std::max(0.0f, b[3]);
}

// Greedy COCO matching of one frame: detections by decreasing score, each to the unmatched
// truth box of its class with the highest IoU at or above the threshold.
struct FrameMatch {
  std::vector<int> object_of_det;   // matched room object per detection, -1 none
  std::vector<char> truth_matched;  // per truth box
};

FrameMatch match_frame(const std::vector<GtBox> &truth, const std::vector<Detection> &det,
                       float score_thr, float iou_thr) {
  std::vector<size_t> order;
  for (size_t i = 0; i < det.size(); ++i)
    if (det[i].score >= score_thr)
      order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return det[a].score > det[b].score; });
  FrameMatch m;
  std::vector<char> &used = m.truth_matched;
  used.assign(truth.size(), 0);
  m.object_of_det.assign(det.size(), -1);
  for (size_t i : order) {
    int best = -1;
    float best_iou = iou_thr;
    for (size_t g = 0; g < truth.size(); ++g) {
      if (used[g] || detection_class_id(truth[g].cls) != det[i].class_id)
        continue;
      const float iou = box_iou(det[i].bbox, truth[g].bbox);
      if (iou >= best_iou) {
        best_iou = iou;
        best = static_cast<int>(g);
      }
    }
    if (best >= 0) {
      used[static_cast<size_t>(best)] = 1;
      m.object_of_det[i] = truth[static_cast<size_t>(best)].object;
    }
  }
  return m;
}

float logistic(float z) {
  return 1.0f / (1.0f + std::exp(-z));
}

}  // namespace

int detection_class_id(const std::string &cls) {
  if (cls == "bottle")
    return 1;
  if (cls == "tin_can")
    return 2;
  return 0;
}

const char *detection_class_name(int class_id) {
  switch (class_id) {
    case 1:
      return "bottle";
    case 2:
      return "tin_can";
    default:
      return "unknown";
  }
}

float box_iou(const std::array<float, 4> &a, const std::array<float, 4> &b) {
  const float x0 = std::max(a[0], b[0]), y0 = std::max(a[1], b[1]);
  const float x1 = std::min(a[0] + a[2], b[0] + b[2]), y1 = std::min(a[1] + a[3], b[1] + b[3]);
  const float inter = std::max(0.0f, x1 - x0) * std::max(0.0f, y1 - y0);
  const float uni = area(a) + area(b) - inter;
  return uni > 0 ? inter / uni : 0.0f;
}

std::vector<Detection> detections_from_link(const link_detections_t &msg) {
  std::vector<Detection> out;
  for (uint8_t i = 0; i < msg.count && i < LINK_MAX_BOXES; ++i) {
    const link_box_t &b = msg.boxes[i];
    Detection d;
    d.class_id = b.class_id;
    d.score = static_cast<float>(b.score) / 255.0f;
    d.bbox = {static_cast<float>(b.xmin), static_cast<float>(b.ymin),
              static_cast<float>(b.xmax) - static_cast<float>(b.xmin),
              static_cast<float>(b.ymax) - static_cast<float>(b.ymin)};
    out.push_back(d);
  }
  return out;
}

DetectionScorer::DetectionScorer(size_t objects, float score_threshold, float iou_threshold)
    : score_thr_(score_threshold), iou_thr_(iou_threshold), first_(objects, -1.0) {}

std::vector<char> DetectionScorer::add_frame(double t_s, const std::vector<GtBox> &truth,
                                             const std::vector<Detection> &det) {
  ++frames_;
  const FrameMatch m = match_frame(truth, det, score_thr_, iou_thr_);
  for (size_t i = 0; i < det.size(); ++i) {
    if (det[i].score < score_thr_)
      continue;
    const int obj = m.object_of_det[i];
    if (obj < 0) {
      ++false_positives_;
      continue;
    }
    if (static_cast<size_t>(obj) < first_.size() && first_[static_cast<size_t>(obj)] < 0)
      first_[static_cast<size_t>(obj)] = t_s;
  }
  return m.truth_matched;
}

int DetectionScorer::objects_found() const {
  int n = 0;
  for (double s : first_)
    n += s >= 0;
  return n;
}

OracleParams oracle_params_load(const std::string &path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception &e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  if (!j.is_object())
    throw std::runtime_error(path + ": expected a JSON object of oracle parameters");
  OracleParams p;
  const std::pair<const char *, float *> fields[] = {{"bias", &p.bias},
                                                     {"size_gain", &p.size_gain},
                                                     {"dist_gain", &p.dist_gain},
                                                     {"blur_gain", &p.blur_gain},
                                                     {"visible_gain", &p.visible_gain},
                                                     {"min_height_px", &p.min_height_px},
                                                     {"box_jitter", &p.box_jitter},
                                                     {"fp_per_frame", &p.fp_per_frame},
                                                     {"score_lo", &p.score_lo},
                                                     {"score_hi", &p.score_hi}};
  for (const auto &[name, dst] : fields) {
    if (!j.contains(name))
      continue;
    const nlohmann::json &v = j[name];
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw std::runtime_error(path + ": " + name + " must be a finite number");
    *dst = v.get<float>();
  }
  if (p.box_jitter < 0 || p.fp_per_frame < 0 || !(p.score_lo <= p.score_hi) || p.score_lo < 0 ||
      p.score_hi > 1)
    throw std::runtime_error(path +
                             ": box_jitter and fp_per_frame must be >= 0 and "
                             "0 <= score_lo <= score_hi <= 1");
  return p;
}

OracleDetector::OracleDetector(const OracleParams &p, uint32_t seed, int width, int height)
    : p_(p), seed_(seed), w_(width), h_(height) {}

float OracleDetector::probability(const GtBox &box, float blur_px) const {
  const float h = box.bbox[3];
  if (!(h >= p_.min_height_px) || !(box.visible > 0))
    return 0.0f;
  const float z = p_.bias + p_.size_gain * std::log(h) + p_.dist_gain * box.distance_m +
                  p_.blur_gain * blur_px + p_.visible_gain * box.visible;
  return logistic(z);
}

std::vector<Detection> OracleDetector::detect(const std::vector<GtBox> &truth, float blur_px,
                                              uint64_t frame_index) const {
  Rng rng(seed_, kOracleStream + frame_index * 0x9E3779B97F4A7C15ull);
  std::vector<Detection> out;
  auto clip_box = [&](std::array<float, 4> b) {
    const float x0 = std::clamp(b[0], 0.0f, static_cast<float>(w_));
    const float y0 = std::clamp(b[1], 0.0f, static_cast<float>(h_));
    const float x1 = std::clamp(b[0] + b[2], 0.0f, static_cast<float>(w_));
    const float y1 = std::clamp(b[1] + b[3], 0.0f, static_cast<float>(h_));
    return std::array<float, 4>{x0, y0, x1 - x0, y1 - y0};
  };
  for (const GtBox &g : truth) {
    const float p = probability(g, blur_px);
    if (!(static_cast<float>(rng.uniform()) < p))
      continue;
    Detection d;
    d.class_id = detection_class_id(g.cls);
    d.score = p_.score_lo + (p_.score_hi - p_.score_lo) * p;
    const float jw = p_.box_jitter * g.bbox[2], jh = p_.box_jitter * g.bbox[3];
    std::array<float, 4> b = g.bbox;
    b[0] += jw * static_cast<float>(rng.gauss());
    b[1] += jh * static_cast<float>(rng.gauss());
    b[2] *= 1.0f + p_.box_jitter * static_cast<float>(rng.gauss());
    b[3] *= 1.0f + p_.box_jitter * static_cast<float>(rng.gauss());
    d.bbox = clip_box(b);
    if (d.class_id > 0 && d.bbox[2] > 1 && d.bbox[3] > 1)
      out.push_back(d);
  }
  if (static_cast<float>(rng.uniform()) < p_.fp_per_frame) {
    Detection d;
    d.class_id = rng.uniform() < 0.5 ? 1 : 2;
    d.score = p_.score_lo + 0.2f * static_cast<float>(rng.uniform());
    const float bw = 8.0f + 30.0f * static_cast<float>(rng.uniform());
    const float bh = bw * (d.class_id == 1 ? 2.5f : 1.5f);
    d.bbox = clip_box({static_cast<float>(rng.uniform()) * (static_cast<float>(w_) - bw),
                       static_cast<float>(rng.uniform()) * (static_cast<float>(h_) - bh), bw, bh});
    out.push_back(d);
  }
  return out;
}

float motion_blur_px(float speed_mps, float yaw_rate_dps, float exposure_ms, float fx_px,
                     float distance_m) {
  const float t = exposure_ms / 1000.0f;
  const float yaw = fx_px * std::fabs(yaw_rate_dps) * 3.14159265f / 180.0f * t;
  const float trans = distance_m > 0.05f ? fx_px * speed_mps * t / distance_m : 0.0f;
  return std::sqrt(yaw * yaw + trans * trans);
}

}  // namespace sim
