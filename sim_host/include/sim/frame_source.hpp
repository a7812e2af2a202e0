/// @file frame_source.hpp
/// Where camera frames come from: the renderer (RenderSource) or a folder of recorded frames
/// (ReplaySource: real AI-deck recordings, PGM/PNG sorted by name, with optional COCO
/// annotations), behind one interface so that both feed the same path to the GAP8 node.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/frame_render.hpp"

namespace sim {

/// A frame source that cannot deliver: a folder without images, an unreadable image,
/// annotations that do not parse. what() names the file and the problem. scout-sim exits with
/// status 1 for it (an input/output failure).
class FrameSourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What the simulation knows when it asks for a frame. A renderer uses it; a replay ignores it.
struct CaptureRequest {
  DronePose pose;
  FrameMotion motion;
  uint64_t frame_index = 0;  ///< frames taken since the start (selects the noise)
};

/// One frame and its ground truth, if any.
struct SourceFrame {
  cv::Mat image;  ///< CV_8UC1
  std::vector<GtBox>
      boxes;  ///< ground truth (replay: from the annotations; visible = 1, object = -1)
  bool has_truth = false;  ///< false: a replayed frame without annotations
  std::string name;        ///< file name (replay) or "render"
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame; false when the source is exhausted (a replay at its end).
  virtual bool next(const CaptureRequest &req, SourceFrame &out) = 0;
};

/// Frames rendered from the request's pose.
class RenderSource : public FrameSource {
 public:
  RenderSource(const Room &room, const CameraRigParams &rig = CameraRigParams());
  bool next(const CaptureRequest &req, SourceFrame &out) override;
  FrameRenderer &renderer() { return renderer_; }

 private:
  FrameRenderer renderer_;
  Frame frame_;
};

/// Frames from a folder: every *.pgm / *.png (any case) sorted by file name; ground truth from
/// `annotations.json` in the folder when present (COCO: images with id and file_name,
/// annotations with image_id, category_id and bbox [x, y, w, h], categories named "bottle" or
/// "tin_can"). Color images are converted to gray. Throws FrameSourceError.
class ReplaySource : public FrameSource {
 public:
  explicit ReplaySource(const std::string &dir);
  bool next(const CaptureRequest &req, SourceFrame &out) override;
  size_t size() const { return files_.size(); }
  const std::vector<std::string> &files() const { return files_; }
  bool annotated() const { return annotated_; }

 private:
  void load_annotations(const std::string &path);
  std::string dir_;
  std::vector<std::string> files_;         ///< names, sorted
  std::vector<std::vector<GtBox>> truth_;  ///< per file
  bool annotated_ = false;
  size_t pos_ = 0;
};

}  // namespace sim
