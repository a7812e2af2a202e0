/// @file camera_model.hpp
/// Geometry of the AI-deck camera (Himax HM01B0): a pinhole with radial distortion (k1, k2),
/// mounted on the drone with a forward/up offset and a pitch, and the sensor model parameters
/// the frame renderer uses (exposure, gain, noise, vignetting). Frames: world x, y horizontal
/// (the room's plane), z up; camera x right, y down, z forward (OpenCV). Yaw 0 looks along +x.
/// Pixel coordinates: the centre of the top-left pixel is (0, 0), u to the right, v down.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

namespace sim {

/// Camera and sensor parameters. Sources: the HM01B0 is a 324 x 244 sensor, the AI-deck release
/// crops it to 320 x 240 grayscale (REFERENCE 4; rotated 180 deg on the deck, delivered upright
/// here); the 87 deg horizontal field of view is REFERENCE 4's figure, *unconfirmed*; k1, k2 are
/// a mild barrel distortion chosen for a small M12-style lens, *unconfirmed* (no calibration of
/// the deck's lens is available). Mounting: the camera faces forward at the drone's height,
/// 3 cm ahead of the centre, level. The STM32 target map (C) uses the same defaults.
struct CameraRigParams {
  int sensor_width = 324;   ///< HM01B0 active pixels (the frame is a centred crop)
  int sensor_height = 244;  ///< HM01B0 active rows
  int width = 320;          ///< frame the AI-deck delivers, pixels (1..sensor_width)
  int height = 240;         ///< frame rows (1..sensor_height)
  float hfov_deg = 87.0f;   ///< horizontal field of view of the frame, edge to edge, deg (REFERENCE
                            ///< 4, unconfirmed), 20..150
  float pitch_deg = 0.0f;   ///< camera pitch, positive = looking up, deg (-60..60)
  float mount_forward_m = 0.03f;  ///< lens ahead of the drone's centre along its heading, m
  float mount_up_m = 0.0f;        ///< lens above the drone's reference height z, m
  float k1 = -0.05f;           ///< radial distortion, x_d = x_u (1 + k1 r^2 + k2 r^4) (unconfirmed)
  float k2 = 0.0f;             ///< radial distortion, 4th order (unconfirmed)
  float exposure_ms = 10.0f;   ///< exposure time, ms (0.1..100); also the motion blur window
  float gain = 1.0f;           ///< analog gain (1..8); scales signal, shot and read noise
  float read_noise_dn = 1.5f;  ///< read noise sigma at gain 1, digital numbers (0..20)
  float electrons_per_dn =
      6.0f;  ///< conversion at gain 1: shot noise sigma = sqrt(S / (this / gain)) DN
  float vignetting =
      0.35f;  ///< corner darkening: gain at the frame corner = 1 - vignetting (0..0.9)
  float blur_sigma_px = 0.6f;  ///< optical blur (lens, focus), Gaussian sigma in pixels (0..3)
  uint64_t seed = 1;           ///< noise seed (same seed and inputs -> same bytes)
};

/// Drone pose in the world: position, m, and heading, deg (counter-clockwise from +x).
struct DronePose {
  float x = 0, y = 0, z = 0.5f;
  float yaw_deg = 0;
};

/// Pinhole + radial distortion camera on the drone. Validates its parameters
/// (std::invalid_argument).
class CameraModel {
 public:
  explicit CameraModel(const CameraRigParams &p = CameraRigParams());
  const CameraRigParams &params() const { return p_; }
  float fx() const { return fx_; }  ///< focal length, pixels (square pixels: fy = fx)
  float cx() const { return cx_; }  ///< principal point = frame centre, (width - 1) / 2
  float cy() const { return cy_; }

  /// Camera-to-world transform for a drone pose (mounting and pitch applied).
  Eigen::Isometry3f pose(const DronePose &drone) const;
  /// The same with the pitch left out (the level "virtual" camera the renderer traces).
  Eigen::Isometry3f level_pose(const DronePose &drone) const;

  /// Projects a point given in camera coordinates; false when it lies behind the lens
  /// (z <= 1 mm). The pixel may lie outside the frame.
  bool project_camera(const Eigen::Vector3f &pc, Eigen::Vector2f &px) const;
  /// Projects a world point seen from `cam` (from pose()).
  bool project(const Eigen::Isometry3f &cam, const Eigen::Vector3f &pw, Eigen::Vector2f &px) const;
  /// Unit ray in camera coordinates through a pixel (distortion removed).
  Eigen::Vector3f ray_camera(const Eigen::Vector2f &px) const;
  /// World ray through a pixel: origin = lens centre, unit direction.
  void ray(const Eigen::Isometry3f &cam, const Eigen::Vector2f &px, Eigen::Vector3f &origin,
           Eigen::Vector3f &dir) const;

  /// Normalised distortion: (x_u, y_u) -> (x_d, y_d).
  Eigen::Vector2f distort(const Eigen::Vector2f &xu) const;
  /// Inverse of distort() (Newton iterations on the radius).
  Eigen::Vector2f undistort(const Eigen::Vector2f &xd) const;

 private:
  float radial(float r2) const { return 1.0f + p_.k1 * r2 + p_.k2 * r2 * r2; }
  CameraRigParams p_;
  float fx_ = 0, cx_ = 0, cy_ = 0;
};

}  // namespace sim
