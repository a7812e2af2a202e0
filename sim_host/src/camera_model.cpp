#include "sim/camera_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sim {
namespace {

constexpr float kDeg = 3.14159265358979323846f / 180.0f;

void check_range(float v, float lo, float hi, const char *name) {
  if (!(v >= lo && v <= hi))
    throw std::invalid_argument(std::string("camera: ") + name + " = " + std::to_string(v) +
                                " is out of range [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
}

void check_params(const CameraRigParams &p) {
  if (p.width < 1 || p.width > p.sensor_width || p.height < 1 || p.height > p.sensor_height)
    throw std::invalid_argument("camera: the frame (" + std::to_string(p.width) + " x " +
                                std::to_string(p.height) + ") must fit the sensor (" +
                                std::to_string(p.sensor_width) + " x " +
                                std::to_string(p.sensor_height) + ")");
  check_range(p.hfov_deg, 20, 150, "hfov_deg");
  check_range(p.pitch_deg, -60, 60, "pitch_deg");
  check_range(p.mount_forward_m, -0.2f, 0.2f, "mount_forward_m");
  check_range(p.mount_up_m, -0.2f, 0.2f, "mount_up_m");
  check_range(p.k1, -0.5f, 0.5f, "k1");
  check_range(p.k2, -0.5f, 0.5f, "k2");
  check_range(p.exposure_ms, 0.1f, 100, "exposure_ms");
  check_range(p.gain, 1, 8, "gain");
  check_range(p.read_noise_dn, 0, 20, "read_noise_dn");
  check_range(p.electrons_per_dn, 0.1f, 1000, "electrons_per_dn");
  check_range(p.vignetting, 0, 0.9f, "vignetting");
  check_range(p.blur_sigma_px, 0, 3, "blur_sigma_px");
}

}  // namespace

CameraModel::CameraModel(const CameraRigParams &p) : p_(p) {
  check_params(p_);
  // The field of view spans the frame edge to edge: the edge of the centre row (u = -0.5) is
  // W/2 pixels from the principal point and sees the ray at hfov/2.
  const float xu = std::tan(0.5f * p_.hfov_deg * kDeg);
  const float xd = xu * radial(xu * xu);
  if (!(xd > 0))
    throw std::invalid_argument("camera: k1, k2 fold the image edge back (no valid focal length)");
  fx_ = 0.5f * static_cast<float>(p_.width) / xd;
  cx_ = 0.5f * static_cast<float>(p_.width - 1);
  cy_ = 0.5f * static_cast<float>(p_.height - 1);
  // The distortion must be one-to-one out to the frame's corners (undistort() relies on it).
  const float hw = 0.5f * static_cast<float>(p_.width) / fx_;
  const float hh = 0.5f * static_cast<float>(p_.height) / fx_;
  const float rd_corner = std::sqrt(hw * hw + hh * hh);
  float prev = 0;
  for (int i = 1;; ++i) {
    const float r = 0.005f * static_cast<float>(i);
    const float rd = r * radial(r * r);
    if (!(rd > prev))
      throw std::invalid_argument("camera: k1, k2 are not one-to-one over the frame");
    if (rd >= rd_corner)
      break;
    if (i > 2000)
      throw std::invalid_argument("camera: the frame corner lies beyond 10 (normalised radius)");
    prev = rd;
  }
}

Eigen::Isometry3f CameraModel::level_pose(const DronePose &d) const {
  const float c = std::cos(d.yaw_deg * kDeg), s = std::sin(d.yaw_deg * kDeg);
  Eigen::Matrix3f r;
  // Columns: camera x (right), y (down), z (forward) in world coordinates.
  r.col(0) = Eigen::Vector3f(s, -c, 0);
  r.col(1) = Eigen::Vector3f(0, 0, -1);
  r.col(2) = Eigen::Vector3f(c, s, 0);
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.linear() = r;
  t.translation() = Eigen::Vector3f(d.x + p_.mount_forward_m * c, d.y + p_.mount_forward_m * s,
                                    d.z + p_.mount_up_m);
  return t;
}

Eigen::Isometry3f CameraModel::pose(const DronePose &d) const {
  Eigen::Isometry3f t = level_pose(d);
  // Pitch up = rotation about the camera's x axis that turns z (forward) toward -y (up).
  t.linear() = t.linear() *
               Eigen::AngleAxisf(p_.pitch_deg * kDeg, Eigen::Vector3f::UnitX()).toRotationMatrix();
  return t;
}

Eigen::Vector2f CameraModel::distort(const Eigen::Vector2f &xu) const {
  return xu * radial(xu.squaredNorm());
}

Eigen::Vector2f CameraModel::undistort(const Eigen::Vector2f &xd) const {
  const float rd = xd.norm();
  if (rd < 1e-9f)
    return xd;
  float r = rd;
  for (int i = 0; i < 20; ++i) {
    const float r2 = r * r;
    const float f = r * radial(r2) - rd;
    const float df = 1.0f + 3.0f * p_.k1 * r2 + 5.0f * p_.k2 * r2 * r2;
    const float step = f / df;
    r -= step;
    if (std::fabs(step) < 1e-7f * (1.0f + r))
      break;
  }
  return xd * (r / rd);
}

bool CameraModel::project_camera(const Eigen::Vector3f &pc, Eigen::Vector2f &px) const {
  if (!(pc.z() > 1e-3f))
    return false;
  const Eigen::Vector2f xd = distort(Eigen::Vector2f(pc.x() / pc.z(), pc.y() / pc.z()));
  px = Eigen::Vector2f(fx_ * xd.x() + cx_, fx_ * xd.y() + cy_);
  return true;
}

bool CameraModel::project(const Eigen::Isometry3f &cam, const Eigen::Vector3f &pw,
                          Eigen::Vector2f &px) const {
  return project_camera(cam.inverse() * pw, px);
}

Eigen::Vector3f CameraModel::ray_camera(const Eigen::Vector2f &px) const {
  const Eigen::Vector2f xu = undistort(Eigen::Vector2f((px.x() - cx_) / fx_, (px.y() - cy_) / fx_));
  return Eigen::Vector3f(xu.x(), xu.y(), 1.0f).normalized();
}

void CameraModel::ray(const Eigen::Isometry3f &cam, const Eigen::Vector2f &px,
                      Eigen::Vector3f &origin, Eigen::Vector3f &dir) const {
  origin = cam.translation();
  dir = cam.linear() * ray_camera(px);
}

}  // namespace sim
