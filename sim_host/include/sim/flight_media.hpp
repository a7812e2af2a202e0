/// @file flight_media.hpp
/// What a closed-loop flight can leave behind besides summary.json: every processed camera
/// frame as a PNG with its boxes (ground truth and detections), a video of the flight (top view
/// and camera view side by side, OpenCV VideoWriter), and the per-object samples that
/// tools/sim/fit_oracle.py fits the oracle detector to.
#pragma once

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/detection.hpp"
#include "sim/flight_nodes.hpp"

namespace cv {
class VideoWriter;
}

namespace sim {

/// Draws boxes on a gray frame: ground truth (green, dashed when partly visible) and
/// detections (red, with class and score). Returns a BGR image.
cv::Mat draw_frame_boxes(const cv::Mat &gray, const std::vector<GtBox> &truth,
                         const std::vector<Detection> &det);

class FlightMedia {
 public:
  /// Opens what cfg asks for (frames_dir created if missing, video_path opened). Throws
  /// std::runtime_error when a folder or file cannot be written.
  FlightMedia(const Room &room, const DetectorConfig &cfg);
  ~FlightMedia();
  /// True when frames must be kept until their detections come back.
  bool wants_images() const { return !frames_dir_.empty() || video_ != nullptr; }
  /// A processed frame with its truth and the detections that crossed the link.
  void frame(uint64_t index, const cv::Mat &image, const std::vector<GtBox> &truth,
             const std::vector<Detection> &det);
  /// Called every firmware step: writes a video frame every 1 / kVideoFps of simulated time.
  void step(const FlightContext &ctx, const std::vector<double> &found);
  /// Closes the video.
  void finish();

  static constexpr int kVideoFps = 10;

 private:
  const Room &room_;
  double fov_deg_;
  std::string frames_dir_;
  std::unique_ptr<cv::VideoWriter> video_;
  std::string video_path_;
  cv::Mat camera_view_;  // the last processed frame with its boxes (BGR)
  int64_t next_video_ms_ = 0;
};

/// detector_samples.csv: one row per ground-truth object per processed frame.
class DetectorSamples {
 public:
  /// "" = nothing written. Throws std::runtime_error when the file cannot be written.
  explicit DetectorSamples(const std::string &path);
  void add(const std::vector<GtBox> &truth, const std::vector<float> &blur_px,
           const std::vector<char> &matched);

 private:
  std::ofstream out_;
  bool on_ = false;
};

}  // namespace sim
