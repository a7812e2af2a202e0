// Frame sources: the replay of a folder (order, gray conversion, COCO annotations) and every
// kind of bad input (no images, unreadable image, annotations that do not parse or do not
// match); the render source gives the renderer's frame.
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "sim/frame_source.hpp"
#include "sim/room.hpp"
#include "unit.h"

namespace {

std::string make_dir() {
  char tmpl[] = "/tmp/scout_replay_XXXXXX";
  const char *d = mkdtemp(tmpl);
  return d ? d : "/tmp";
}

void write(const std::string &path, const std::string &text) {
  std::ofstream(path, std::ios::binary) << text;
}

cv::Mat gray(int value) {
  return cv::Mat(240, 320, CV_8UC1, cv::Scalar(value));
}

// Runs f expecting a FrameSourceError whose message contains `want`.
template <typename F>
void expect_error(F f, const std::string &want) {
  std::string got = "(no error)";
  try {
    f();
  } catch (const sim::FrameSourceError &e) {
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

const char *kCoco =
    "{\"images\": [{\"id\": 7, \"file_name\": \"b.png\", \"width\": 320, \"height\": 240}],"
    " \"annotations\": [{\"id\": 1, \"image_id\": 7, \"category_id\": 2, \"bbox\": [10, 20, 5, 8]},"
    " {\"id\": 2, \"image_id\": 7, \"category_id\": 1, \"bbox\": [50, 60, 7, 20]}],"
    " \"categories\": [{\"id\": 1, \"name\": \"bottle\"}, {\"id\": 2, \"name\": \"tin_can\"}]}";

void test_replay_order_and_truth() {
  const std::string dir = make_dir();
  UT_CHECK(cv::imwrite(dir + "/b.png", gray(20)));
  UT_CHECK(cv::imwrite(dir + "/a.pgm", gray(10)));
  cv::Mat color(240, 320, CV_8UC3, cv::Scalar(30, 30, 30));
  UT_CHECK(cv::imwrite(dir + "/c.PNG", color));
  write(dir + "/notes.txt", "not a frame");
  write(dir + "/annotations.json", kCoco);
  sim::ReplaySource src(dir);
  UT_EQ(src.size(), 3);
  UT_CHECK(src.annotated());
  sim::SourceFrame f;
  const sim::CaptureRequest req;
  const char *names[] = {"a.pgm", "b.png", "c.PNG"};
  const int values[] = {10, 20, 30};
  for (int i = 0; i < 3; ++i) {
    UT_CHECK(src.next(req, f));
    UT_CHECK(f.name == names[i]);
    UT_EQ(f.image.type(), CV_8UC1);
    UT_EQ(f.image.at<uint8_t>(100, 100), values[i]);
    UT_CHECK(f.has_truth);
    UT_EQ(f.boxes.size(), i == 1 ? 2 : 0);
  }
  UT_CHECK(!src.next(req, f));
  sim::ReplaySource again(dir);
  again.next(req, f);
  again.next(req, f);
  if (UT_CHECK(f.boxes.size() == 2)) {
    UT_CHECK(f.boxes[0].cls == "tin_can");
    UT_NEAR(f.boxes[0].bbox[1], 20, 0);
    UT_CHECK(f.boxes[1].cls == "bottle");
    UT_NEAR(f.boxes[1].bbox[3], 20, 0);
  }
}

void test_replay_errors() {
  expect_error([] { sim::ReplaySource s("/nonexistent/scout/frames"); },
               "/nonexistent/scout/frames: cannot open the frame folder");
  const std::string empty = make_dir();
  write(empty + "/readme.txt", "x");
  expect_error([&] { sim::ReplaySource s(empty); }, ": no .pgm or .png images in the frame folder");
  const std::string bad = make_dir();
  write(bad + "/frame0.png", "this is not a png");
  expect_error(
      [&] {
        sim::ReplaySource s(bad);
        sim::SourceFrame f;
        s.next({}, f);
      },
      "frame0.png: cannot read the image");
  const std::string ann = make_dir();
  UT_CHECK(cv::imwrite(ann + "/b.png", gray(1)));
  const std::string d = ann + "/annotations.json";
  write(d, "{\"images\": [");
  expect_error([&] { sim::ReplaySource s(ann); }, "annotations.json: invalid JSON");
  std::string coco = kCoco;
  write(d, coco.replace(coco.find("\"tin_can\""), 9, "\"can\""));
  expect_error(
      [&] { sim::ReplaySource s(ann); },
      "annotations.json:categories[1].name: must be \"bottle\" or \"tin_can\" (got \"can\")");
  coco = kCoco;
  write(d, coco.replace(coco.find("b.png"), 5, "x.png"));
  expect_error([&] { sim::ReplaySource s(ann); },
               "annotations.json:images[0].file_name: \"x.png\" is not an image of the folder");
  coco = kCoco;
  write(d, coco.replace(coco.find("[10, 20, 5, 8]"), 14, "[10, 20, 5]"));
  expect_error([&] { sim::ReplaySource s(ann); },
               "annotations.json:annotations[0].bbox: must be [x, y, w, h]");
  coco = kCoco;
  write(d, coco.replace(coco.find("\"image_id\": 7"), 13, "\"image_id\": 8"));
  expect_error([&] { sim::ReplaySource s(ann); },
               "annotations.json:annotations[0].image_id: names no image");
  write(d, "{\"images\": []}");
  expect_error([&] { sim::ReplaySource s(ann); }, "annotations.json:categories: must be an array");
}

void test_render_source() {
  const sim::Room room = sim::room_load(std::string(SCOUT_ROOMS_DIR) + "/paper.json");
  sim::RenderSource src(room);
  sim::FrameRenderer direct(room);
  sim::CaptureRequest req;
  req.pose.x = 0.75f;
  req.pose.y = 2.75f;
  req.frame_index = 5;
  sim::SourceFrame f;
  sim::Frame g;
  UT_CHECK(src.next(req, f));
  direct.render(req.pose, req.motion, 5, g);
  UT_EQ(cv::norm(f.image, g.image, cv::NORM_L1), 0);
  UT_EQ(f.boxes.size(), g.boxes.size());
  UT_CHECK(f.has_truth);
  UT_CHECK(f.boxes.size() >= 2);  // the centre bottle and tin can are in view from the start
}

const ut_case_t kCases[] = {UT_CASE(test_replay_order_and_truth), UT_CASE(test_replay_errors),
                            UT_CASE(test_render_source)};

}  // namespace

int main() {
  return ut_run("sim_camera_source", kCases, UT_COUNT(kCases));
}
