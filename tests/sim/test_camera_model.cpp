// Camera geometry: focal length from the field of view, projection of known points against the
// pinhole + radial distortion formulas, the pose (yaw, mounting, pitch), back-projection.
#include <cmath>
#include <stdexcept>

#include "sim/camera_model.hpp"
#include "unit.h"

namespace {

constexpr float kDeg = 3.14159265358979323846f / 180.0f;

sim::CameraRigParams rig(float k1, float k2 = 0.0f, float pitch = 0.0f) {
  sim::CameraRigParams p;
  p.k1 = k1;
  p.k2 = k2;
  p.pitch_deg = pitch;
  return p;
}

void test_defaults() {
  const sim::CameraRigParams p;
  UT_EQ(p.width, 320);
  UT_EQ(p.height, 240);
  UT_NEAR(p.hfov_deg, 87.0f, 0);
  UT_NEAR(p.pitch_deg, 0.0f, 0);
  UT_NEAR(p.mount_forward_m, 0.03f, 1e-7f);
  UT_NEAR(p.mount_up_m, 0.0f, 0);
  UT_NEAR(p.k1, -0.05f, 1e-7f);
  UT_NEAR(p.k2, 0.0f, 0);
  const sim::CameraModel cam(p);
  // The edge ray of the centre row (u = -0.5) is hfov / 2 off the axis.
  const float xu = std::tan(43.5f * kDeg);
  UT_NEAR(cam.fx(), 160.0f / (xu * (1.0f - 0.05f * xu * xu)), 1e-3f);
  UT_NEAR(cam.cx(), 159.5f, 0);
  UT_NEAR(cam.cy(), 119.5f, 0);
  const Eigen::Vector3f edge = cam.ray_camera(Eigen::Vector2f(-0.5f, 119.5f));
  UT_NEAR(std::atan2(-edge.x(), edge.z()) / kDeg, 43.5f, 1e-3f);
  // Without distortion: the plain pinhole focal length.
  const sim::CameraModel pin(rig(0));
  UT_NEAR(pin.fx(), 160.0f / xu, 1e-3f);
}

// A point 2 m ahead of the lens, 0.5 m to its left and 0.2 m below it is (-0.5, 0.2, 2) in
// camera coordinates (x right, y down, z forward).
void check_projection(float k1, float k2) {
  const sim::CameraModel cam(rig(k1, k2));
  sim::DronePose d;
  d.x = 1.0f;
  d.y = 2.0f;
  d.z = 0.5f;
  d.yaw_deg = 0;
  const Eigen::Isometry3f pose = cam.pose(d);
  UT_NEAR(pose.translation().x(), 1.03f, 1e-6f);
  UT_NEAR(pose.translation().y(), 2.0f, 1e-6f);
  UT_NEAR(pose.translation().z(), 0.5f, 1e-6f);
  Eigen::Vector2f px;
  UT_CHECK(cam.project(pose, Eigen::Vector3f(3.03f, 2.5f, 0.3f), px));
  const float xu = -0.25f, yu = 0.1f, r2 = xu * xu + yu * yu;
  const float dist = 1.0f + k1 * r2 + k2 * r2 * r2;
  UT_NEAR(px.x(), cam.cx() + cam.fx() * xu * dist, 1e-3f);
  UT_NEAR(px.y(), cam.cy() + cam.fx() * yu * dist, 1e-3f);
  UT_CHECK(px.x() < cam.cx());  // left of the axis -> left in the image
  UT_CHECK(px.y() > cam.cy());  // below -> down in the image
  // Back-projection: the ray through the pixel passes through the point.
  Eigen::Vector3f o, dir;
  cam.ray(pose, px, o, dir);
  const Eigen::Vector3f want = (Eigen::Vector3f(3.03f, 2.5f, 0.3f) - o).normalized();
  UT_NEAR(dir.dot(want), 1.0f, 1e-6f);
  // Behind the camera: not projected.
  UT_CHECK(!cam.project(pose, Eigen::Vector3f(0.0f, 2.0f, 0.5f), px));
}

void test_projection_pinhole() {
  check_projection(0.0f, 0.0f);
}
void test_projection_distorted() {
  check_projection(-0.05f, 0.0f);
  check_projection(-0.12f, 0.02f);
}

void test_yaw_and_pitch() {
  const sim::CameraModel cam(rig(-0.05f));
  sim::DronePose d;
  d.x = 2;
  d.y = 1;
  d.z = 0.5f;
  d.yaw_deg = 90;  // looking along +y
  Eigen::Vector2f px;
  const Eigen::Isometry3f pose = cam.pose(d);
  UT_NEAR(pose.translation().y(), 1.03f, 1e-6f);
  UT_CHECK(cam.project(pose, Eigen::Vector3f(2.0f, 4.0f, 0.5f), px));
  UT_NEAR(px.x(), cam.cx(), 1e-3f);
  UT_NEAR(px.y(), cam.cy(), 1e-3f);
  // +x is to the right when looking along +y.
  UT_CHECK(cam.project(pose, Eigen::Vector3f(2.5f, 4.0f, 0.5f), px));
  UT_CHECK(px.x() > cam.cx() + 10);
  // Pitched up by 10 deg: a point straight ahead at lens height lands below the centre.
  const sim::CameraModel up(rig(0, 0, 10));
  d.yaw_deg = 0;
  UT_CHECK(up.project(up.pose(d), Eigen::Vector3f(5.0f, 1.0f, 0.5f), px));
  UT_NEAR(px.x(), up.cx(), 1e-3f);
  UT_NEAR(px.y(), up.cy() + up.fx() * std::tan(10 * kDeg), 1e-2f);
  // The level pose ignores the pitch.
  UT_CHECK(up.project(up.level_pose(d), Eigen::Vector3f(5.0f, 1.0f, 0.5f), px));
  UT_NEAR(px.y(), up.cy(), 1e-3f);
}

void test_undistort_roundtrip() {
  const sim::CameraModel cam(rig(-0.1f, 0.01f));
  float worst = 0;
  for (float x = -1.2f; x <= 1.2f; x += 0.1f)
    for (float y = -0.9f; y <= 0.9f; y += 0.1f) {
      const Eigen::Vector2f xu(x, y);
      worst = std::max(worst, (cam.undistort(cam.distort(xu)) - xu).norm());
    }
  UT_CHECK(worst < 1e-5f);
  // Every corner pixel back-projects to a ray that projects back onto it.
  for (float u : {-0.5f, 319.5f})
    for (float v : {-0.5f, 239.5f}) {
      Eigen::Vector2f px;
      UT_CHECK(cam.project_camera(cam.ray_camera(Eigen::Vector2f(u, v)), px));
      UT_NEAR(px.x(), u, 1e-3f);
      UT_NEAR(px.y(), v, 1e-3f);
    }
}

void test_invalid() {
  int thrown = 0;
  for (int k = 0; k < 4; ++k) {
    sim::CameraRigParams p;
    if (k == 0)
      p.width = 400;  // wider than the sensor
    if (k == 1)
      p.hfov_deg = 170;
    if (k == 2)
      p.k1 = 0.5f, p.k2 = -0.5f;  // folds over inside the frame
    if (k == 3)
      p.gain = 0.5f;
    try {
      const sim::CameraModel cam(p);
    } catch (const std::invalid_argument &) {
      ++thrown;
    }
  }
  UT_EQ(thrown, 4);
}

const ut_case_t kCases[] = {UT_CASE(test_defaults),
                            UT_CASE(test_projection_pinhole),
                            UT_CASE(test_projection_distorted),
                            UT_CASE(test_yaw_and_pitch),
                            UT_CASE(test_undistort_roundtrip),
                            UT_CASE(test_invalid)};

}  // namespace

int main() {
  return ut_run("sim_camera_model", kCases, UT_COUNT(kCases));
}
