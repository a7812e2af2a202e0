/// @file frame_render.hpp
/// The AI-deck camera image: renders the 320 x 240 8-bit grayscale frame the HM01B0 would deliver
/// from a drone pose in a room (docs/sim.md, "Camera"), with per-object ground-truth boxes.
///
/// The room is made of vertical prisms standing on a flat floor (walls, box and cylinder
/// obstacles, the objects as stacks of coaxial cylinders) under a flat ceiling. A level virtual
/// pinhole camera is ray-cast one pixel column at a time (each column of a level pinhole image
/// is a vertical plane: one 2-D ray per column finds every prism it crosses, sorted by distance;
/// per pixel the nearest prism side, top, the floor or the ceiling wins, which is an exact depth
/// test). A precomputed map (cv::remap) then applies the camera's pitch and lens distortion.
/// Sensor effects: exposure and gain, motion blur along the image motion over the exposure,
/// optical blur, vignetting, shot + read noise, 8-bit quantisation. Deterministic: the same
/// inputs and seed give the same bytes.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/camera_model.hpp"
#include "sim/room.hpp"

namespace sim {

/// Motion of the drone during the exposure (for the motion blur).
struct FrameMotion {
  float vx = 0, vy = 0;    ///< world-frame velocity, m/s
  float yaw_rate_dps = 0;  ///< deg/s, counter-clockwise positive
};

/// Ground truth of one object in one frame.
struct GtBox {
  int object = -1;  ///< index into Room::objects
  std::string cls;  ///< "bottle" or "tin_can"
  std::array<float, 4>
      bbox{};  ///< visible pixels' box [x, y, w, h] (COCO: top-left corner, pixel i spans [i, i+1))
  std::array<float, 4> bbox_full{};  ///< the whole (unoccluded) object's box, clipped to the frame
  float visible = 0;  ///< visible fraction of the object's unoccluded, unclipped image area, 0..1
  int area_px = 0;    ///< visible pixels in the frame
  float distance_m = 0;  ///< horizontal distance camera -> object axis
};

/// One rendered frame.
struct Frame {
  cv::Mat image;             ///< CV_8UC1, height x width
  std::vector<GtBox> boxes;  ///< objects with at least one visible pixel, in Room::objects order
};

/// Time spent per stage, summed over frames (filled when RenderStats is passed to render()).
struct RenderStats {
  double trace_ms = 0, shade_ms = 0, blur_ms = 0, remap_ms = 0, sensor_ms = 0, truth_ms = 0;
  int frames = 0;
};

/// Thrown when a pose cannot be rendered (outside the room, inside an obstacle).
class PoseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FrameRenderer {
 public:
  /// Builds the scene, textures and lens maps for a room (validated: rooms from room_parse;
  /// the renderer keeps its own copy).
  /// Throws std::invalid_argument for camera parameters it cannot render (a pitch that turns
  /// part of the view past vertical).
  FrameRenderer(const Room &room, const CameraRigParams &rig = CameraRigParams());
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer &) = delete;
  FrameRenderer &operator=(const FrameRenderer &) = delete;

  /// Renders the frame seen from `pose`. `frame_index` and the rig's seed select the noise.
  /// Throws PoseError when the camera lies outside the walls or inside an obstacle, or below
  /// the floor / above the ceiling.
  void render(const DronePose &pose, const FrameMotion &motion, uint64_t frame_index, Frame &out,
              RenderStats *stats = nullptr);
  /// The ground truth of the frame render() would give from `pose` (the same boxes, visible
  /// fractions and distances, bit for bit) without its pixels: depth and object ids only, for
  /// the oracle detector. Throws PoseError as render() does.
  void render_truth(const DronePose &pose, std::vector<GtBox> &boxes);
  /// Checks that a pose can be rendered (the same checks as render()); "" when it can.
  std::string pose_problem(const DronePose &pose) const;
  const CameraModel &camera() const;
  const Room &room() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Object dimensions used by the renderer: the room's override or the class default
/// (bottle 0.25 m tall, 0.07 m across; tin can 0.12 m, 0.066 m).
float object_height_m(const RoomObject &o);
float object_diameter_m(const RoomObject &o);

}  // namespace sim
