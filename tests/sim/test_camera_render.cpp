// Frame renderer: a known object lands where the camera model predicts, ground-truth boxes and
// occlusion (hidden behind an obstacle, half occluded, half out of the frame), determinism, the
// sensor effects (exposure, gain, vignetting, motion blur) and the room's appearance fields.
#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "sim/frame_render.hpp"
#include "sim/room.hpp"
#include "unit.h"

namespace {

constexpr float kDeg = 3.14159265358979323846f / 180.0f;

// A 6 m x 4 m room; `extra` is inserted as more top-level fields.
sim::Room make_room(const std::string &objects, const std::string &obstacles = "[]",
                    const std::string &extra = "") {
  const std::string text =
      "{\"name\": \"t\", \"bounds\": [[0, 0], [6, 4]], \"cell\": 0.5, \"ceiling_m\": 2.5,"
      " \"walls\": [[[0, 0], [6, 0], [6, 4], [0, 4], [0, 0]]], \"obstacles\": " +
      obstacles + ", \"objects\": " + objects + extra +
      ", \"start\": {\"pos\": [0.5, 0.5], \"yaw_deg\": 0}}";
  return sim::room_parse(text, "t.json");
}

sim::DronePose pose(float x, float y, float yaw, float z = 0.5f) {
  sim::DronePose p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.yaw_deg = yaw;
  return p;
}

const sim::GtBox *find(const sim::Frame &f, int object) {
  for (const auto &b : f.boxes)
    if (b.object == object)
      return &b;
  return nullptr;
}

// COCO box edges of a vertical cylinder (radius r, height h) at distance D straight ahead of a
// level camera at height zc, from the pinhole + k1 formulas (no renderer code involved).
void predicted_box(const sim::CameraModel &cam, float D, float r, float h, float zc, float box[4]) {
  const float k1 = cam.params().k1, f = cam.fx();
  auto px = [&](float xu, float yu, float &u, float &v) {
    const float d = 1 + k1 * (xu * xu + yu * yu);
    u = cam.cx() + f * xu * d + 0.5f;
    v = cam.cy() + f * yu * d + 0.5f;
  };
  const float alpha = std::asin(r / D), along = std::sqrt(D * D - r * r) * std::cos(alpha);
  float left = 1e9f, right = -1e9f, top, bottom, u, v;
  for (float z : {0.0f, h}) {
    px(-std::tan(alpha), (zc - z) / along, u, v);
    left = std::min(left, u);
    px(std::tan(alpha), (zc - z) / along, u, v);
    right = std::max(right, u);
  }
  px(0, (zc - h) / (D + r), u, top);
  px(0, zc / (D - r), u, bottom);
  box[0] = left;
  box[1] = top;
  box[2] = right - left;
  box[3] = bottom - top;
}

void test_known_object() {
  for (float k1 : {0.0f, -0.05f}) {
    const sim::Room room = make_room("[{\"class\": \"tin_can\", \"pos\": [3.0, 2.0]}]");
    sim::CameraRigParams rig;
    rig.k1 = k1;
    sim::FrameRenderer r(room, rig);
    sim::Frame f;
    r.render(pose(1.0f, 2.0f, 0), {}, 0, f);
    UT_EQ(f.image.cols, 320);
    UT_EQ(f.image.rows, 240);
    UT_EQ(f.image.type(), CV_8UC1);
    UT_EQ(f.boxes.size(), 1);
    const sim::GtBox *b = find(f, 0);
    if (!UT_CHECK(b != nullptr))
      return;
    UT_CHECK(b->cls == "tin_can");
    float want[4];
    predicted_box(r.camera(), 3.0f - 1.03f, 0.033f, 0.12f, 0.5f, want);
    for (int i = 0; i < 4; ++i)
      UT_NEAR(b->bbox_full[i], want[i], 0.15f);
    // The visible pixels' box matches the outline to the pixel.
    for (int i = 0; i < 4; ++i)
      UT_NEAR(b->bbox[i], want[i], 1.5f);
    UT_NEAR(b->visible, 1.0f, 0.05f);
    UT_NEAR(b->distance_m, 1.97f, 1e-3f);
    UT_CHECK(b->area_px > 0.6f * want[2] * want[3]);
  }
}

void test_occlusion() {
  const std::string can = "[{\"class\": \"bottle\", \"pos\": [3.0, 2.0]}]";
  // A 0.6 m wide box between the camera and the bottle hides it.
  {
    const sim::Room room =
        make_room(can, "[{\"box\": {\"center\": [2.0, 2.0], \"size\": [0.2, 0.6]}}]");
    sim::FrameRenderer r(room);
    sim::Frame f;
    r.render(pose(1.0f, 2.0f, 0), {}, 0, f);
    UT_CHECK(find(f, 0) == nullptr);
  }
  // A box whose edge lies on the line of sight hides the right half (the -y side).
  {
    const sim::Room room =
        make_room(can, "[{\"box\": {\"center\": [2.0, 1.7], \"size\": [0.2, 0.6]}}]");
    sim::FrameRenderer r(room);
    sim::Frame f;
    r.render(pose(1.0f, 2.0f, 0), {}, 0, f);
    const sim::GtBox *b = find(f, 0);
    if (UT_CHECK(b != nullptr)) {
      UT_NEAR(b->visible, 0.5f, 0.1f);
      UT_CHECK(b->bbox[2] < 0.7f * b->bbox_full[2]);
      UT_NEAR(b->bbox[0], b->bbox_full[0], 1.5f);  // the left edge stays
    }
  }
  // A low box (0.2 m) hides the lower half of the bottle only.
  {
    const sim::Room room = make_room(
        can, "[{\"box\": {\"center\": [2.0, 2.0], \"size\": [0.2, 0.6], \"height_m\": 0.2}}]");
    sim::FrameRenderer r(room);
    sim::Frame f;
    r.render(pose(1.0f, 2.0f, 0, 0.3f), {}, 0, f);
    const sim::GtBox *b = find(f, 0);
    if (UT_CHECK(b != nullptr)) {
      UT_CHECK(b->visible > 0.3f && b->visible < 0.9f);
      UT_CHECK(b->bbox[3] < b->bbox_full[3] - 2);
    }
  }
  // One object behind another of the same kind: the far one is partly hidden.
  {
    const sim::Room room = make_room(
        "[{\"class\": \"tin_can\", \"pos\": [2.0, 2.0]}, {\"class\": \"tin_can\", \"pos\": [3.0, "
        "2.02]}]");
    sim::FrameRenderer r(room);
    sim::Frame f;
    r.render(pose(1.0f, 2.0f, 0, 0.15f), {}, 0, f);
    const sim::GtBox *near = find(f, 0), *far = find(f, 1);
    UT_CHECK(near != nullptr && near->visible > 0.95f);
    UT_CHECK(far == nullptr || far->visible < 0.6f);
  }
}

void test_frame_clipping() {
  // Pinhole: the frame's left edge is the vertical plane at 43.5 deg; an object on it is cut in
  // half. Behind the camera: not listed.
  const sim::Room room = make_room(
      "[{\"class\": \"bottle\", \"pos\": [3.0, 2.0]}, {\"class\": \"bottle\", \"pos\": [0.5, "
      "2.0]}]");
  sim::CameraRigParams rig;
  rig.k1 = 0;
  rig.mount_forward_m = 0;
  sim::FrameRenderer r(room, rig);
  sim::Frame f;
  r.render(pose(1.0f, 2.0f, -43.5f), {}, 0, f);
  const sim::GtBox *b = find(f, 0);
  if (UT_CHECK(b != nullptr)) {
    UT_NEAR(b->visible, 0.5f, 0.08f);
    UT_NEAR(b->bbox[0], 0.0f, 0);
    UT_NEAR(b->bbox_full[0], 0.0f, 0);
  }
  UT_CHECK(find(f, 1) == nullptr);
}

void test_determinism() {
  const sim::Room room = make_room("[{\"class\": \"bottle\", \"pos\": [3.0, 2.0]}]");
  sim::CameraRigParams rig;
  rig.seed = 7;
  sim::FrameRenderer a(room, rig), b(room, rig);
  sim::Frame fa, fb, fc;
  const sim::DronePose p = pose(1.0f, 1.5f, 20);
  a.render(p, {}, 3, fa);
  b.render(p, {}, 3, fb);
  UT_EQ(cv::norm(fa.image, fb.image, cv::NORM_L1), 0);
  a.render(p, {}, 3, fc);  // the same renderer again
  UT_EQ(cv::norm(fa.image, fc.image, cv::NORM_L1), 0);
  a.render(p, {}, 4, fc);  // the next frame: other noise
  UT_CHECK(cv::norm(fa.image, fc.image, cv::NORM_L1) > 1000);
  rig.seed = 8;
  sim::FrameRenderer c(room, rig);
  c.render(p, {}, 3, fc);  // other seed: other noise, same scene
  const double l1 = cv::norm(fa.image, fc.image, cv::NORM_L1) / (320.0 * 240.0);
  UT_CHECK(l1 > 0.5 && l1 < 8);
  UT_EQ(fa.boxes.size(), fc.boxes.size());
}

double mean_of(const cv::Mat &m, const cv::Rect &r) {
  return cv::mean(m(r))[0];
}

void test_sensor_effects() {
  const std::string plain =
      ", \"appearance\": {\"walls\": {\"texture\": \"plain\", \"brightness\": 0.4}, "
      "\"light\": {\"falloff\": 0}}";
  const sim::Room room = make_room("[]", "[]", plain);
  sim::CameraRigParams rig;
  rig.read_noise_dn = 0;
  rig.electrons_per_dn = 1000;
  const sim::DronePose facing_wall = pose(5.6f, 2.0f, 0, 1.25f);  // 0.37 m from the wall
  sim::Frame f;
  const cv::Rect centre(140, 100, 40, 40), corner(0, 0, 20, 20);
  sim::FrameRenderer base(room, rig);
  base.render(facing_wall, {}, 0, f);
  const double c1 = mean_of(f.image, centre);
  UT_CHECK(c1 > 30 && c1 < 120);
  UT_CHECK(mean_of(f.image, corner) < 0.8 * c1);  // vignetting
  rig.exposure_ms = 20;
  sim::FrameRenderer longer(room, rig);
  longer.render(facing_wall, {}, 0, f);
  UT_NEAR(mean_of(f.image, centre) / c1, 2.0, 0.1);
  rig.exposure_ms = 10;
  rig.gain = 1.5f;
  rig.vignetting = 0;
  sim::FrameRenderer gained(room, rig);
  gained.render(facing_wall, {}, 0, f);
  UT_NEAR(mean_of(f.image, centre) / c1, 1.5, 0.08);
  UT_CHECK(mean_of(f.image, corner) > 0.95 * mean_of(f.image, centre));
}

double sharpness(const cv::Mat &img) {
  cv::Mat a, b;
  img(cv::Rect(1, 0, 319, 240)).convertTo(a, CV_32F);
  img(cv::Rect(0, 0, 319, 240)).convertTo(b, CV_32F);
  return cv::norm(a, b, cv::NORM_L1);
}

void test_motion_blur() {
  const sim::Room room = make_room("[{\"class\": \"bottle\", \"pos\": [3.0, 2.0]}]");
  sim::CameraRigParams rig;
  rig.read_noise_dn = 0;
  rig.electrons_per_dn = 1000;
  sim::FrameRenderer r(room, rig);
  sim::Frame still, turning, moving;
  const sim::DronePose p = pose(1.0f, 2.0f, 0);
  r.render(p, {}, 0, still);
  sim::FrameMotion m;
  m.yaw_rate_dps = 400;  // 4 deg in 10 ms, about 13 pixels
  r.render(p, m, 0, turning);
  UT_CHECK(sharpness(turning.image) < 0.8 * sharpness(still.image));
  sim::FrameMotion slow;
  slow.vx = 0.05f;  // 0.5 mm in 10 ms: no visible blur
  r.render(p, slow, 0, moving);
  UT_CHECK(sharpness(moving.image) > 0.95 * sharpness(still.image));
  UT_EQ(turning.boxes.size(), still.boxes.size());
}

void test_pose_errors() {
  const sim::Room room =
      make_room("[]", "[{\"circle\": {\"center\": [3.0, 2.0], \"radius\": 0.3}}]");
  sim::FrameRenderer r(room);
  sim::Frame f;
  int thrown = 0;
  for (const sim::DronePose &p : {pose(7.0f, 2.0f, 0), pose(3.0f, 2.1f, 0),
                                  pose(1.0f, 1.0f, 0, 3.0f), pose(1.0f, 1.0f, 0, -0.2f)}) {
    try {
      r.render(p, {}, 0, f);
    } catch (const sim::PoseError &) {
      ++thrown;
    }
  }
  UT_EQ(thrown, 4);
  UT_CHECK(r.pose_problem(pose(7.0f, 2.0f, 0)).find("outside the walls") != std::string::npos);
  UT_CHECK(r.pose_problem(pose(1.0f, 1.0f, 0)).empty());
}

void test_appearance() {
  const std::string dark = ", \"appearance\": {\"floor\": {\"brightness\": 0.1}}";
  const std::string bright = ", \"appearance\": {\"floor\": {\"brightness\": 0.6}, \"seed\": 3}";
  sim::Frame fd, fb;
  const cv::Rect floor_rows(0, 200, 320, 40);
  {
    sim::FrameRenderer r(make_room("[]", "[]", dark));
    r.render(pose(1.0f, 2.0f, 0), {}, 0, fd);
  }
  {
    sim::FrameRenderer r(make_room("[]", "[]", bright));
    r.render(pose(1.0f, 2.0f, 0), {}, 0, fb);
  }
  UT_CHECK(mean_of(fb.image, floor_rows) > 3 * mean_of(fd.image, floor_rows));
  // Object size overrides change the image size of the object.
  sim::FrameRenderer tall(
      make_room("[{\"class\": \"bottle\", \"pos\": [3.0, 2.0], \"height_m\": 0.5, "
                "\"diameter_m\": 0.1}]"));
  tall.render(pose(1.0f, 2.0f, 0), {}, 0, fd);
  sim::FrameRenderer normal(make_room("[{\"class\": \"bottle\", \"pos\": [3.0, 2.0]}]"));
  normal.render(pose(1.0f, 2.0f, 0), {}, 0, fb);
  if (UT_CHECK(fd.boxes.size() == 1 && fb.boxes.size() == 1)) {
    UT_CHECK(fd.boxes[0].bbox[3] > 1.6f * fb.boxes[0].bbox[3]);
    UT_NEAR(fd.boxes[0].bbox[2] / fb.boxes[0].bbox[2], 0.1f / 0.07f, 0.25f);
  }
  UT_NEAR(sim::object_height_m(make_room("[{\"class\": \"tin_can\", \"pos\": [1, 1]}]").objects[0]),
          0.12f, 1e-6f);
}

void expect_room_error(const std::string &extra, const std::string &objects,
                       const std::string &want) {
  std::string got = "(no error)";
  try {
    make_room(objects, "[]", extra);
  } catch (const sim::RoomError &e) {
    got = e.what();
  }
  if (!UT_CHECK(got.find(want) != std::string::npos)) {
    ut_print("    wanted: ");
    ut_print(want.c_str());
    ut_print("\n    got:    ");
    ut_print(got.c_str());
    ut_print("\n");
  }
}

void test_room_fields() {
  const sim::Room r = make_room(
      "[{\"class\": \"bottle\", \"pos\": [1, 1], \"height_m\": 0.3}]", "[]",
      ", \"wall_height_m\": 2.2, \"appearance\": {\"floor\": {\"texture\": \"tiles\", "
      "\"brightness\": 0.3, \"contrast\": 0.5, \"scale_m\": 0.4}, \"light\": {\"level\": 0.5, "
      "\"falloff\": 0.6, \"pos\": [2, 2]}, \"seed\": 9}");
  UT_NEAR(r.wall_height(), 2.2, 1e-9);
  UT_CHECK(r.appearance.floor.texture == sim::Surface::Texture::kTiles);
  UT_NEAR(r.appearance.floor.scale_m, 0.4, 1e-9);
  UT_NEAR(r.appearance.light_level, 0.5, 1e-9);
  UT_CHECK(!r.appearance.light_at_center);
  UT_EQ(r.appearance.seed, 9);
  UT_NEAR(r.objects[0].height_m, 0.3, 1e-9);
  UT_NEAR(make_room("[]").wall_height(), 2.5, 1e-9);
  const std::string obj = "[]";
  expect_room_error(", \"wall_height_m\": 0", obj,
                    "t.json:wall_height_m: must lie in [0.1, 20] (got 0)");
  expect_room_error(", \"appearance\": {\"floor\": {\"texture\": \"marble\"}}", obj,
                    "t.json:appearance.floor.texture: must be \"plain\", \"noise\", \"tiles\" or "
                    "\"planks\" (got \"marble\")");
  expect_room_error(", \"appearance\": {\"walls\": {\"brightness\": 2}}", obj,
                    "t.json:appearance.walls.brightness: must lie in [0, 1] (got 2)");
  expect_room_error(", \"appearance\": {\"lights\": 1}", obj,
                    "t.json:appearance.lights: unknown field");
  expect_room_error(", \"appearance\": {\"light\": {\"pos\": [9, 1]}}", obj,
                    "t.json:appearance.light.pos: (9, 1) lies outside the bounds");
  expect_room_error("", "[{\"class\": \"bottle\", \"pos\": [1, 1], \"height_m\": 5}]",
                    "t.json:objects[0].height_m: must lie in [0.02, 2] (got 5)");
  expect_room_error("", "[{\"class\": \"tin_can\", \"pos\": [1, 1], \"diameter_m\": \"x\"}]",
                    "t.json:objects[0].diameter_m: must be a number, got a string");
  std::string got = "(no error)";
  try {
    make_room("[]", "[{\"circle\": {\"center\": [2, 2], \"radius\": 0.2, \"height_m\": -1}}]");
  } catch (const sim::RoomError &e) {
    got = e.what();
  }
  UT_CHECK(got.find("t.json:obstacles[0].circle.height_m: must lie in [0.01, 20] (got -1)") !=
           std::string::npos);
}

const ut_case_t kCases[] = {
    UT_CASE(test_known_object), UT_CASE(test_occlusion),      UT_CASE(test_frame_clipping),
    UT_CASE(test_determinism),  UT_CASE(test_sensor_effects), UT_CASE(test_motion_blur),
    UT_CASE(test_pose_errors),  UT_CASE(test_appearance),     UT_CASE(test_room_fields)};

}  // namespace

int main() {
  return ut_run("sim_camera_render", kCases, UT_COUNT(kCases));
}
